#pragma once
// Error types. Configuration and programming errors are exceptions that carry context (what is
// wrong, where, how to fix it); expected outcomes (timeouts, no improvement) are status values
// returned by the interfaces, never exceptions.
//
// Every class has its destructor defined out of line in error.cpp (the key function), so that
// its vtable and type info live in the core library: an error thrown inside a plugin stays valid
// after the plugin is unloaded while the exception unwinds (the registry owning the library is
// often destroyed on the way to the handler that prints it).
#include <stdexcept>
#include <string>

namespace reconplan {

/// Base of every reconplan exception. what() is one line a user can act on.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~Error() override;
};

/// Bad configuration: unknown key, wrong type, value out of range. what() starts with file:line:col.
class ConfigError : public Error {
 public:
  using Error::Error;
  ~ConfigError() override;
};

/// Bad input data: unreadable or invalid mesh, point cloud, raster, pose file.
class InputError : public Error {
 public:
  using Error::Error;
  ~InputError() override;
};

/// A plugin could not be found, loaded or constructed.
class PluginError : public Error {
 public:
  using Error::Error;
  ~PluginError() override;
};

/// Code inside a plugin failed: it threw something other than a reconplan Error (a std::exception
/// or any other type). what() names the plugin.
class PluginFailure : public Error {
 public:
  using Error::Error;
  ~PluginFailure() override;
};

/// A device (GPU) problem: no device, driver too old, out of memory.
class DeviceError : public Error {
 public:
  using Error::Error;
  ~DeviceError() override;
};

}  // namespace reconplan
