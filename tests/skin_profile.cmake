# The one skin-profile table (scene/skin_profile.hpp) against d'Eon & Luebke's published values.
skin_add_test(test_skin_profile SOURCES test_skin_profile.cpp LIBS skin_scene)
