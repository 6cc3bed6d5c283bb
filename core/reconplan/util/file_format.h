#pragma once
// What kind of file an input is, by its first bytes rather than its name: a `.las` file must not
// reach the raster reader, a PLY renamed `.txt` is still a PLY, and a LAZ file (compressed LAS)
// gets an error that says how to convert it.
#include <filesystem>
#include <string_view>

namespace reconplan {

enum class FileFormat { Ply, Obj, Off, Las, Laz, CityJson, Tiff, Unknown };

const char* file_format_name(FileFormat format);

/// The format of the file at `path` from its content (magic bytes; OBJ and CityJSON by their
/// first statements); the extension only where the content is ambiguous (an OBJ without a `v`
/// line near the start). Throws InputError if the file cannot be opened or is a directory.
FileFormat detect_file_format(const std::filesystem::path& path);

/// True if `header` (the first bytes of a file starting with "LASF") announces compressed points
/// (LAZ sets bit 7 or 6 of the point data record format, byte 104 of the LAS header).
bool las_is_compressed(std::string_view header);

}  // namespace reconplan
