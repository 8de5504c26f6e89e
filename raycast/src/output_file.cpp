// Output files replaced safely (output_file.h): checks, temp file + rename, signal cleanup.
#include "vvrt/raycast/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>

#include "vvrt/raycast/error.h"

namespace vvrt {

namespace {

// ---- Temporary files a signal handler can remove (only async-signal-safe work in it) ----
constexpr int kSlots = 16;
constexpr std::size_t kPathBytes = 4096;
char gTempPaths[kSlots][kPathBytes];
std::atomic<bool> gTempUsed[kSlots];
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

void removeTempsAndReraise(int sig) {
  for (int i = 0; i < kSlots; ++i) {
    if (gTempUsed[i].load(std::memory_order_acquire)) ::unlink(gTempPaths[i]);
  }
  ::raise(sig);  // SA_RESETHAND restored the default: the process ends by the signal, as it would have
}

void installSignalCleanupOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int k = 0; k < 3; ++k) {
      struct sigaction current {};
      ::sigaction(kSignals[k], nullptr, &current);
      // Only the default disposition (death) is replaced: an ignored signal stays ignored
      // (nohup), and a program with its own handler (a window that quits cleanly) keeps it;
      // its writes then finish or unwind normally and remove the temporary file themselves.
      if (current.sa_handler != SIG_DFL || (current.sa_flags & SA_SIGINFO) != 0) continue;
      struct sigaction ours {};
      ours.sa_handler = removeTempsAndReraise;
      sigemptyset(&ours.sa_mask);
      ours.sa_flags = SA_RESETHAND;
      ::sigaction(kSignals[k], &ours, nullptr);
    }
  });
}

// A registered temporary path: registered before the file exists, so no signal can leave it.
class TempSlot {
 public:
  explicit TempSlot(const std::string& path) {
    installSignalCleanupOnce();
    if (path.size() >= kPathBytes) throw InputError(path + ": cannot write (" + std::strerror(ENAMETOOLONG) + ")");
    for (int i = 0; i < kSlots && slot_ < 0; ++i) {
      bool expected = false;
      // Claim with a sentinel, copy the name, then publish: the handler sees whole names only.
      if (claimed_[i].compare_exchange_strong(expected, true)) {
        std::memcpy(gTempPaths[i], path.c_str(), path.size() + 1);
        gTempUsed[i].store(true, std::memory_order_release);
        slot_ = i;
      }
    }
    if (slot_ < 0) throw InputError(path + ": cannot write (too many output files at once)");
  }
  ~TempSlot() {
    gTempUsed[slot_].store(false, std::memory_order_release);
    claimed_[slot_].store(false);
  }
  TempSlot(const TempSlot&) = delete;
  TempSlot& operator=(const TempSlot&) = delete;

 private:
  static inline std::atomic<bool> claimed_[kSlots];
  int slot_ = -1;
};

std::string reason(int err) { return std::strerror(err); }

std::string kindOf(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string folderOf(const std::string& path) {
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return folder.empty() ? "." : folder;
}

// The checks of checkOutputPath; returns whether a regular file is there (and its status).
bool inspect(const std::string& path, const std::string& what, struct stat& st) {
  if (path.empty()) throw InputError(what + ": no file name given");
  bool exists = false;
  if (::lstat(path.c_str(), &st) == 0) {
    exists = true;
    if (S_ISLNK(st.st_mode)) {
      throw InputError(what + ": " + path +
                       " is a symbolic link; vvrt does not write through links (name the file itself)");
    }
    if (!S_ISREG(st.st_mode)) {
      throw InputError(what + ": " + path + " is " + kindOf(st.st_mode) + "; vvrt only replaces regular files");
    }
  } else if (errno != ENOENT) {
    throw InputError(what + ": " + path + ": cannot use (" + reason(errno) + ")");
  }
  const std::string folder = folderOf(path);
  struct stat dir {};
  if (::stat(folder.c_str(), &dir) != 0)
    throw InputError(what + ": " + path + ": cannot write in " + folder + " (" + reason(errno) + ")");
  if (!S_ISDIR(dir.st_mode)) throw InputError(what + ": " + path + ": " + folder + " is not a directory");
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw InputError(what + ": " + path + ": cannot write in " + folder + " (" + reason(errno) + ")");
  }
  return exists;
}

std::string temporaryBeside(const std::string& path) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rng() % 1000000000ull);
}

bool writeAll(int fd, std::string_view contents) {
  errno = 0;
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += std::size_t(n);
  }
  return true;
}

}  // namespace

void checkOutputPath(const std::string& path, const std::string& what) {
  struct stat st {};
  inspect(path, what, st);
}

bool sameOutputFile(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ea), ea);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, eb), eb);
  if (!ea && !eb && ca == cb) return true;
  struct stat sa {
  }, sb{};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void replaceFile(const std::string& path, const std::string& contents) {
  replaceFileStreaming(path, [&](const ByteSink& sink) { sink(contents); });
}

void replaceFileStreaming(const std::string& path, const std::function<void(const ByteSink&)>& produce) {
  struct stat old {};
  const bool replacing = inspect(path, path, old);
  const std::string tmp = temporaryBeside(path);
  const TempSlot slot(tmp);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(path + ": cannot write (" + reason(errno) + ")");
  // Whatever goes wrong from here (a write, the producer itself), the temporary file goes.
  struct Cleanup {
    const std::string& tmp;
    int fd;
    bool done = false;
    ~Cleanup() {
      if (fd >= 0) ::close(fd);
      if (!done) ::unlink(tmp.c_str());
    }
  } cleanup{tmp, fd};
  const auto fail = [&](int err) { throw InputError(path + ": cannot write (" + reason(err) + ")"); };
  produce([&](std::string_view bytes) {
    if (!writeAll(fd, bytes)) fail(errno != 0 ? errno : EIO);
  });
  if (replacing) {
    // The replaced file's permissions stay (0600 must not become 0644); root keeps its owner.
    if (::geteuid() == 0 && (old.st_uid != 0 || old.st_gid != 0) && ::fchown(fd, old.st_uid, old.st_gid) != 0)
      fail(errno);
    if (::fchmod(fd, old.st_mode & 07777) != 0) fail(errno);
  }
  cleanup.fd = -1;
  if (::close(fd) != 0) fail(errno);
  // Checked again just before the rename: a link or FIFO planted meanwhile is not replaced.
  struct stat now {};
  if (::lstat(path.c_str(), &now) == 0 && !S_ISREG(now.st_mode)) {
    throw InputError(path + ": cannot write (it became " + kindOf(now.st_mode) + " while vvrt was working)");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail(errno);
  cleanup.done = true;
}

}  // namespace vvrt
