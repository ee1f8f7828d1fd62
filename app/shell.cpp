#include "app/shell.h"

#include <unistd.h>
#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace bubbles {

bool executable_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  const std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string exe = (end > start ? dirs.substr(start, end - start) : ".") + "/" + name;
    std::error_code ec;
    if (::access(exe.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(exe, ec)) return true;
    start = end + 1;
  }
  return false;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace bubbles
