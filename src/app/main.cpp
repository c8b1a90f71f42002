// skinrender: real-time texture-space skin rendering on headless GLES 3 (EGL or OSMesa).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "render_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "skinrender: texture-space diffusion skin rendering (Gosselin, Sander & Mitchell "
      "2004) on a headless OpenGL ES 3 context"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every subcommand");

  skin::RenderOptions render_options;
  CLI::App* render =
      app.add_subcommand("render", "Render a scene to a PNG (default: the built-in head)");
  skin::addRenderOptions(*render, &render_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, naming the option, and the documented exit code for bad input.
    std::cerr << "skinrender: " << e.what() << " (see skinrender "
              << (render->parsed() ? "render " : "") << "--help)\n";
    return 2;
  }
  if (render->parsed()) return skin::runRender(render_options);
  return 2;
}
