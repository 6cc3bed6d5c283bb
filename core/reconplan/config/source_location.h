#pragma once
#include <string>

namespace reconplan {

/// Where a configuration value came from: a YAML file position (1-based line and column), a
/// `--set` override on the command line, or a built-in default.
struct SourceLocation {
  std::string file;   ///< path of the YAML file, "--set" or "<default>"
  int line = 0;       ///< 1-based; 0 when not from a file
  int column = 0;     ///< 1-based; 0 when not from a file

  /// "file:line:column", or just the file when line is 0.
  std::string str() const;
};

}  // namespace reconplan
