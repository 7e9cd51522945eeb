#pragma once
// Atomic file output: content goes to a temporary file beside the target, is flushed to disk
// and renamed over the target, so readers never see a half-written file and an interrupted
// run leaves either the old file or the new one.
#include <filesystem>
#include <string>
#include <string_view>

namespace rb {

void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);
std::string ReadFile(const std::filesystem::path& path);  // throws rb::Error naming the file

// Removes the temporaries a killed writer left in `dir`: WriteFileAtomic's "NAME.tmp.PID" and
// a figure's ".tmp-PID-NAME", each only if process PID is no longer alive.
void RemoveStaleTemporaries(const std::filesystem::path& dir);

// Output locations checked before any work, so an unwritable --out (/proc/x, a parent that is
// a file, a read-only mount) is a clear error at the start, not after an hour of fitting.
// Creates `dir` (and parents) and a probe file in it, removed again; throws rb::Error naming
// `what` (e.g. "--out") and the path.
void CheckWritableDirectory(const std::filesystem::path& dir, const std::string& what);
// The same for a file to be written: it must not be a directory, and its folder is checked.
void CheckWritableFile(const std::filesystem::path& file, const std::string& what);

}  // namespace rb
