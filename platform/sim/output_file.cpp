#include "platform/sim/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <vector>

namespace zvp {

namespace {

std::string sys_error() { return std::strerror(errno); }

std::string folder_of(const std::string& path) {
  auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// "" when a new file can be created in `folder` (tried with a probe file that is removed).
std::string folder_problem(const std::string& folder) {
  std::string probe = folder + "/.zvp_probe_XXXXXX";
  std::vector<char> buf(probe.begin(), probe.end());
  buf.push_back('\0');
  const int fd = mkstemp(buf.data());
  if (fd < 0) return "cannot create a file in folder '" + folder + "': " + sys_error();
  close(fd);
  unlink(buf.data());
  return "";
}


// Paths the signal handler removes: fixed storage, so the handler needs no allocation.
constexpr int kMaxPaths = 64;
constexpr size_t kPathLen = 4096;
struct SignalPath {
  char path[kPathLen];
  volatile sig_atomic_t used;
  bool dir;
};
SignalPath g_paths[kMaxPaths];
char g_tmp[kPathLen];
volatile sig_atomic_t g_tmp_set = 0;
constexpr int kMaxChildren = 512;
volatile sig_atomic_t g_children[kMaxChildren];  // 0: free

void remove_dir_files(const char* dir) {
  // Best effort: a folder holding only files (a sweep's per-point outputs).
  DIR* d = opendir(dir);
  if (!d) return;
  char buf[kPathLen];
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] == '.' && (e->d_name[1] == 0 || (e->d_name[1] == '.' && e->d_name[2] == 0)))
      continue;
    std::snprintf(buf, sizeof buf, "%s/%s", dir, e->d_name);
    unlink(buf);
  }
  closedir(d);
  rmdir(dir);
}

void on_signal(int sig) {
  // The children first: they remove their own temporary files, and write no more into a
  // folder removed below.
  for (auto& c : g_children)
    if (c > 0) kill(static_cast<pid_t>(c), sig);
  for (auto& c : g_children)
    if (c > 0) {
      while (waitpid(static_cast<pid_t>(c), nullptr, 0) < 0 && errno == EINTR) {
      }
      c = 0;
    }
  if (g_tmp_set) unlink(g_tmp);
  for (auto& p : g_paths)
    if (p.used) {
      if (p.dir) remove_dir_files(p.path);
      else unlink(p.path);
    }
  _exit(128 + sig);
}

}  // namespace

std::string output_path_problem(const std::string& path) {
  if (path.empty()) return "is empty";
  if (path.back() == '/') return "names a folder (ends with '/'); accepted a file path";
  struct stat st;
  if (stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return "is a directory; accepted a file path";
    if (!S_ISREG(st.st_mode)) {
      // A device such as /dev/null is written in place.
      const int fd = open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
      if (fd < 0) return sys_error();
      close(fd);
      return "";
    }
    if (access(path.c_str(), W_OK) != 0) return sys_error();
    // Replaced through a temporary file in the same folder.
    return folder_problem(folder_of(path));
  }
  if (errno != ENOENT) return sys_error();
  const std::string folder = folder_of(path);
  struct stat fs;
  if (stat(folder.c_str(), &fs) != 0) return "folder '" + folder + "': " + sys_error();
  if (!S_ISDIR(fs.st_mode)) return "'" + folder + "' is not a folder";
  return folder_problem(folder);
}

std::string input_file_problem(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return sys_error();
  if (S_ISDIR(st.st_mode)) return "is a directory";
  if (!S_ISREG(st.st_mode)) return "is not a regular file";
  if (st.st_size == 0) return "is empty";
  if (access(path.c_str(), R_OK) != 0) return sys_error();
  return "";
}

std::string write_file_atomic(const std::string& path, const std::string& content) {
  struct stat st;
  const bool device = stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
  if (device) {
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return sys_error();
    const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
    const bool closed = std::fclose(f) == 0;
    return ok && closed ? "" : sys_error();
  }
  const std::string tmpl = folder_of(path) + "/." +
                           path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1) +
                           ".tmp_XXXXXX";
  if (tmpl.size() >= kPathLen) return "path too long";
  std::snprintf(g_tmp, sizeof g_tmp, "%s", tmpl.c_str());
  const int fd = mkstemp(g_tmp);
  if (fd < 0) return sys_error();
  g_tmp_set = 1;
  std::string err;
  size_t off = 0;
  while (off < content.size()) {
    const ssize_t n = write(fd, content.data() + off, content.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = sys_error();
      break;
    }
    off += static_cast<size_t>(n);
  }
  // The new file gets the permissions a plain create would give (mkstemp makes it 0600).
  const mode_t mask = umask(0);
  umask(mask);
  if (err.empty() && fchmod(fd, 0666 & ~mask) != 0) err = sys_error();
  if (close(fd) != 0 && err.empty()) err = sys_error();
  if (err.empty() && std::rename(g_tmp, path.c_str()) != 0) err = sys_error();
  if (!err.empty()) unlink(g_tmp);
  g_tmp_set = 0;
  return err;
}

void install_output_signal_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void remove_on_signal(const std::string& path, bool dir) {
  if (path.size() >= kPathLen) return;
  for (auto& p : g_paths)
    if (!p.used) {
      std::snprintf(p.path, sizeof p.path, "%s", path.c_str());
      p.dir = dir;
      p.used = 1;
      return;
    }
}

void forget_on_signal(const std::string& path) {
  for (auto& p : g_paths)
    if (p.used && path == p.path) p.used = 0;
}

pid_t fork_child() {
  // A signal between fork() and the registration would miss the child: blocked until then.
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, &old);
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  } else if (pid > 0) {
    for (auto& c : g_children)
      if (c == 0) {
        c = pid;
        break;
      }
  }
  sigprocmask(SIG_SETMASK, &old, nullptr);
  return pid;
}

void forget_child_on_signal(pid_t pid) {
  for (auto& c : g_children)
    if (c == pid) c = 0;
}

}  // namespace zvp
