#include "raildyn/commands/plot.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "raildyn/core/error.hpp"

extern char** environ;

namespace raildyn {

namespace {

namespace fs = std::filesystem;

/// Exit code of plot.py when it cannot import matplotlib or NumPy.
constexpr int kNoMatplotlib = 4;

/// Runs `argv` (argv[0] looked up on the PATH); returns its exit code, or 127
/// if it cannot be started.
int spawn_and_wait(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

std::string plot_script_path() {
  if (const char* env = std::getenv("RAILDYN_PLOT_SCRIPT"); env && *env) {
    if (!fs::is_regular_file(env)) throw InputError(fmt::format("RAILDYN_PLOT_SCRIPT={}: no such file", env));
    return env;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> tried;
  if (!ec) {
    const fs::path dir = exe.parent_path();
    for (const fs::path& p : {dir / "share/raildyn/plot.py", dir / "../share/raildyn/plot.py"}) {
      if (fs::is_regular_file(p)) return fs::weakly_canonical(p).string();
      tried.push_back(p);
    }
  }
  std::string list;
  for (const auto& p : tried) list += (list.empty() ? "" : ", ") + p.string();
  throw InputError(fmt::format("raildyn plot: plot.py not found (looked at {}); set RAILDYN_PLOT_SCRIPT",
                               list.empty() ? std::string("nothing: /proc/self/exe unreadable") : list));
}

int plot_command(const PlotOptions& o) {
  if (o.format != "png" && o.format != "pdf")
    throw InputError(fmt::format("--format {}: expected png or pdf", o.format));
  if (!fs::is_directory(o.folder)) throw InputError(fmt::format("raildyn plot: {}: not a folder", o.folder));
  const std::string script = plot_script_path();
  std::vector<std::string> pythons;
  if (const char* env = std::getenv("RAILDYN_PYTHON"); env && *env) {
    pythons.push_back(env);
  } else {
    pythons = {"python3", "/usr/bin/python3"};
  }
  ::setenv("RAILDYN_PLOT_CALLER", "raildyn", 1);  // plot.py: no message of its own on a failed import
  std::vector<std::string> why;
  for (const auto& python : pythons) {
    std::vector<std::string> args = {python, script, o.folder, "--format", o.format, "--dpi", std::to_string(o.dpi)};
    if (o.quiet) args.push_back("--quiet");
    const int code = spawn_and_wait(args);
    if (code == 127) {
      why.push_back(fmt::format("{}: not found", python));
    } else if (code == kNoMatplotlib) {
      why.push_back(fmt::format("{}: cannot import matplotlib and numpy", python));
    } else {
      return code;
    }
  }
  throw InputError(fmt::format("raildyn plot needs Python 3 with matplotlib and NumPy (Debian: apt-get install "
                               "python3-matplotlib python3-numpy; or set RAILDYN_PYTHON): {}",
                               fmt::join(why, "; ")));
}

}  // namespace raildyn
