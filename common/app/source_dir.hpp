#pragma once
// The checkout this build was configured from (where the view's page and the test certificates are found
// when nothing else is given), and an installed copy's own shared files (docs/INSTALL.md). kSourceDir is
// defined in a source generated at configure time, alone: an object that embedded the path would differ in
// every clone, and a clone in another folder would miss the compiler cache.
#include <optional>
#include <string>

namespace forcelink::app {
extern const char* const kSourceDir;

/// PREFIX/share/forcelink when this program runs as PREFIX/bin/NAME next to it (an installed copy: the
/// package's /usr/bin), else nothing (a build tree's program). From the program's own path, not from the
/// prefix it was configured with, so that a package staged elsewhere or a copy moved with its tree still
/// finds its files.
std::optional<std::string> installed_data_dir();

/// A shared file or folder: `installed` under installed_data_dir() for an installed program, `in_checkout`
/// under kSourceDir for a build tree's (the checkout an installed copy was built from may be gone, or be
/// another version).
std::string shared_path(const std::string& in_checkout, const std::string& installed);
}  // namespace forcelink::app
