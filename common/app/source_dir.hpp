#pragma once
// The checkout this build was configured from (where the view's page and the test certificates are found
// when nothing else is given). Defined in a source generated at configure time, alone: an object that
// embedded the path would differ in every clone, and a clone in another folder would miss the compiler cache.
namespace forcelink::app {
extern const char* const kSourceDir;
}  // namespace forcelink::app
