// SPDX-License-Identifier: Apache-2.0
// Reading and writing whole files like a good Unix tool (util/, below every stage): outputs follow
// symlinks to their targets, files are replaced atomically through a temporary in the target's
// folder (fsync of the file and of its folder, mode kept, temporaries removed on every error
// path and on SIGINT/SIGTERM, stale temporaries of a killed run removed by the next one), and
// FIFOs, character devices and `-` are written as streams. The driver, the Python module and
// the tools all write through this one writer.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace mpg {

/// Reads a whole file; returns nullopt and sets `error` ("PATH: cannot open: REASON") when it
/// cannot be read (missing, a directory, unreadable).
std::optional<std::string> read_file(const std::string& path, std::string& error);

/// What write_file_atomic does with a regular file that has several hard links.
enum class Replace {
  /// Replace it by rename like any other file: the other links keep the old contents.
  file,
  /// Rewrite it in place, as `fmt -i` does: truncate and write, then fsync, so that every link
  /// sees the new text (not atomic; a file with one link is still replaced by rename).
  existing,
};

/// The one writer of output files, for every command and binding. Where `path` leads decides
/// how it is written:
///  - `-`, `/dev/stdout`, `/dev/stderr`, `/dev/fd/N` or `/proc/self/fd/N`: the open descriptor
///    (`-` and descriptor 1 are the standard output of set_standard_output), as a stream;
///  - a symlink: followed, link by link, to its final target, which is written as below (the
///    links stay; a dangling link gets its target created);
///  - a regular file, or nothing yet: atomically, through `.NAME.tmpPID` in the target's folder,
///    fsynced, renamed over the target, and the folder fsynced. Readers see the old or the new
///    contents, never a mix. An existing file keeps its mode (and, where the process may, its
///    owner); a new one gets 0666 & ~umask. The temporary is removed on any failure and when
///    the process gets SIGINT or SIGTERM during the write; temporaries `.NAME.tmpPID` of
///    processes that no longer run (a kill -9) are removed first;
///  - a FIFO or a character device (/dev/null, a terminal): opened and written as a stream;
///  - anything else (a folder, a socket, a block device): refused.
/// Returns false and sets `error` ("PATH: cannot write: REASON", with " (-> TARGET)" after a
/// followed link) on failure; a file is then unchanged and no temporary is left.
bool write_file_atomic(const std::string& path, std::string_view contents, std::string& error,
                       Replace mode = Replace::file);

/// Whether `path` names the standard output for write_file_atomic: `-`, `/dev/stdout`,
/// `/dev/fd/1` or `/proc/self/fd/1`.
bool is_standard_output(std::string_view path) noexcept;

/// The descriptor write_file_atomic writes `-` and descriptor 1 to (STDOUT_FILENO unless set):
/// a driver that sends its own printout to stderr while an output goes to stdout moves the
/// original standard output here.
void set_standard_output(int fd) noexcept;

}  // namespace mpg
