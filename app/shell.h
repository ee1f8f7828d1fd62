#pragma once
/// Running outside tools (ffmpeg for `preview`, gnuplot for `validate --report`): finding
/// them on PATH and quoting their arguments for /bin/sh.
#include <string>

namespace bubbles {

/// True when PATH holds an executable regular file called `name` (an empty PATH entry
/// means the current folder, as for the shell).
bool executable_on_path(const std::string& name);

/// `s` as one single-quoted /bin/sh word ('it'\''s').
std::string shell_quote(const std::string& s);

}  // namespace bubbles
