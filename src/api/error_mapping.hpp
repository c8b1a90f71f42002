// The internal layers' exceptions as the public Error kinds: whose fault it is, in one line.
#pragma once

#include <new>
#include <stdexcept>
#include <string>

#include "config/config_error.hpp"
#include "gl/gl.hpp"
#include "platform/gl_context.hpp"
#include "scene/input_error.hpp"
#include "setup/bad_option.hpp"
#include "skin/skin.hpp"

namespace skin::api {

// Runs `work`; rethrows what it throws as skin::api::Error, prefixed with `subject` where the
// message does not already say what it is about.
template <typename Work>
auto translateErrors(const std::string& subject, Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const Error&) {
    throw;
  } catch (const InputError& e) {
    throw Error(Error::Kind::kBadInput, e.what());
  } catch (const ConfigError& e) {
    throw Error(Error::Kind::kBadInput, e.what());
  } catch (const BadOption& e) {
    throw Error(Error::Kind::kBadInput, e.what());
  } catch (const PlatformError& e) {
    throw Error(Error::Kind::kUnsupported, e.what());
  } catch (const GlError& e) {
    throw Error(Error::Kind::kGl, e.what());
  } catch (const std::bad_alloc&) {
    throw Error(Error::Kind::kGl, subject + ": out of memory");
  } catch (const std::exception& e) {
    throw Error(Error::Kind::kGl, subject + ": " + e.what());
  }
}

}  // namespace skin::api
