#include "reconplan/util/error.h"

namespace reconplan {

// The key functions (see error.h): the classes' vtables are emitted here only.
Error::~Error() = default;
ConfigError::~ConfigError() = default;
InputError::~InputError() = default;
PluginError::~PluginError() = default;
PluginFailure::~PluginFailure() = default;
DeviceError::~DeviceError() = default;

}  // namespace reconplan
