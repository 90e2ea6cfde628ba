// Writing output files whole or not at all.
//
// Contract
// - `write_file_atomically(path, content)` writes `content` to a new temporary file in the
//   directory of `path` (so that the final rename stays on one file system), flushes it to
//   disk, and renames it over `path`. Readers of `path` see either the old file or the whole
//   new one, never a part.
// - On any failure (directory missing or not writable, disk full, `path` a directory ...) the
//   temporary file is removed, `path` is left as it was, and `FileError` is thrown with the
//   message "PATH: cannot write: REASON" (REASON from the system, e.g. "No such file or
//   directory").
// - A new file gets the permissions a plain open(2) with mode 0666 would give (umask applies).
// - A symbolic link stays a link: the file it points to is replaced. What is not a regular
//   file (/dev/null, /dev/stdout, a FIFO) cannot be replaced and is written in place, with no
//   atomicity (a rename over /dev/null, as root, would put a plain file there).
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace algvor {

struct FileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

void write_file_atomically(const std::string& path, const std::string& content);

/// The same for content made in pieces: `produce(sink)` calls sink(data, size) as often as
/// it likes (e.g. write_geojson). If `produce` throws, the temporary file is removed and the
/// exception propagates unchanged; `path` is left as it was.
using FileSink = std::function<void(const char* data, std::size_t size)>;
void write_file_atomically(const std::string& path,
                           const std::function<void(const FileSink&)>& produce);

/// Reads a whole file; throws FileError "PATH: cannot read: REASON".
std::string read_file(const std::string& path);

} // namespace algvor
