#include "io/output.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::io {
namespace fs = std::filesystem;

namespace {

// The temporaries of the process, in fixed storage so that a signal handler can remove them without
// allocating or locking (unlink is async-signal-safe).
constexpr int kSlots = 512;
constexpr size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being written, 2 complete (waiting for the commit)
  char temp[kPathMax];
};
Slot g_slots[kSlots];

std::mutex g_mutex;  // guards everything below
struct Completed {
  int slot;
  std::string temp, target, path;
};
std::vector<Completed> g_completed;
bool g_transaction = false;
std::vector<CallPath> g_paths;
std::vector<std::string> g_targets;  // targets claimed by the open transaction
unsigned g_counter = 0;

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction g_previous[3];
struct sigaction g_previous_xfsz;

extern "C" void remove_temporaries_and_die(int sig) {
  for (auto& s : g_slots) {
    const int state = s.state.load(std::memory_order_acquire);
    if (state == 1 || state == 2) ::unlink(s.temp);  // not -1: its name is being copied in
  }
  // SA_RESETHAND restored the default action: the signal, pending while we run, ends the process on return.
  ::raise(sig);
}

int claim_slot(const std::string& temp) {
  if (temp.size() + 1 > kPathMax) throw IoError(temp + ": path too long");
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, -1)) {
      std::memcpy(g_slots[i].temp, temp.c_str(), temp.size() + 1);
      g_slots[i].state.store(1, std::memory_order_release);
      return i;
    }
  }
  throw Error(ExitCode::kInternal, "more than " + std::to_string(kSlots) + " outputs open at once");
}

void release_slot(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0, std::memory_order_release);
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return nullptr;
}

/// Where the data go: the path itself, or the final target of a chain of symlinks.
fs::path resolve_target(const std::string& path, const std::string& flag) {
  fs::path p = path;
  std::error_code ec;
  for (int i = 0; i < 40; ++i) {
    if (!fs::is_symlink(p, ec)) return p;
    fs::path t = fs::read_symlink(p, ec);
    if (ec) return p;
    p = t.is_absolute() ? t : p.parent_path() / t;
  }
  throw UsageError(flag + path + ": too many levels of symbolic links");
}

void check_target(const fs::path& target, const std::string& path, const std::string& flag) {
  struct stat st;
  if (::stat(target.c_str(), &st) == 0) {
    if (const char* kind = kind_of(st.st_mode))
      throw UsageError(flag + path + ": is " + kind + ", not a file; an output must be a regular file name");
    return;
  }
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError(flag + path + ": cannot write: the folder " + dir.string() + " does not exist");
}

/// Removes `NAME.tmp.PID[.N]` beside `target` whose process no longer runs.
void remove_stale_temporaries(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = temporary_stem(target.string()) + ".tmp.";
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const size_t dot = rest.find('.');
    const std::string pid_text = rest.substr(0, dot);
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    if (dot != std::string::npos) {
      const std::string n = rest.substr(dot + 1);
      if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
    }
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid <= 0 || pid == long(::getpid())) continue;
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    std::error_code rm;
    if (!fs::is_regular_file(it->symlink_status(rm))) continue;
    if (fs::remove(it->path(), rm)) log::info("removed " + it->path().string() + ", left by process " + pid_text + " which no longer runs");
  }
}

std::string flag_prefix(const std::string& flag) { return flag.empty() ? "" : flag + " "; }

// The longest ".tmp.PID.N" suffix: a PID and a counter of up to 10 digits each.
constexpr size_t kTempSuffix = 5 + 10 + 1 + 10;

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

std::string temporary_stem(const std::string& target) {
  const fs::path t = target;
  const std::string name = t.filename().string();
  const fs::path dir = t.parent_path().empty() ? fs::path(".") : t.parent_path();
  const long limit = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  const size_t name_max = limit > 0 ? size_t(limit) : 255;
  if (name.size() + kTempSuffix <= name_max) return name;
  // A name near NAME_MAX keeps a prefix and a hash of the whole name: still one stem per output name, so
  // that the next writer of the same name finds a killed run's temporary.
  char hash[20];
  std::snprintf(hash, sizeof hash, "~%016llx", static_cast<unsigned long long>(fnv1a(name)));
  size_t keep = name_max > kTempSuffix + 17 ? name_max - kTempSuffix - 17 : 0;
  while (keep > 0 && (static_cast<unsigned char>(name[keep]) & 0xC0) == 0x80) --keep;  // whole UTF-8 characters
  return name.substr(0, keep) + hash;
}

std::string write_failure(const std::string& path, int err) {
  std::string why;
  switch (err) {
    case ENOSPC: why = "no space left on the device (disk full)"; break;
    case EFBIG: why = "the file would exceed the file-size limit (ulimit -f) or the file system's largest file"; break;
    case EDQUOT: why = "disk quota exceeded"; break;
    case 0: why = "write error (disk full?)"; break;
    default: why = std::string(std::strerror(err)) + " (disk full?)"; break;
  }
  return path + ": cannot write: " + why;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a), ea), cb = fs::weakly_canonical(fs::absolute(b), eb);
  if (ea || eb) return fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal();
  return ca == cb;
}

void check_output_path(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  check_target(resolve_target(path, flag_prefix(flag)), path, flag_prefix(flag));
}

void check_input_path(const std::string& path, const std::string& flag) {
  struct stat st;
  if (path.empty() || ::stat(path.c_str(), &st) != 0 || S_ISDIR(st.st_mode)) return;
  if (const char* kind = kind_of(st.st_mode))
    throw InputError(path, "", std::string("is ") + kind + ", not a regular file (" + flag + " needs a file)");
}

void require_readable(const std::string& path, const std::string& what) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw IoError(path + ": " + (errno == ENOENT ? std::string("no such file") : std::strerror(errno)) + " (" + what + ")");
  if (S_ISDIR(st.st_mode)) throw IoError(path + ": is a folder, not a file (" + what + ")");
  check_input_path(path, what);
  if (::access(path.c_str(), R_OK) != 0)
    throw IoError(path + ": cannot open for reading: " + std::strerror(errno) + " (" + what + ")");
}

void require_writable_folder(const std::string& path, const std::string& what) {
  fs::path p = fs::absolute(fs::path(path)).lexically_normal();
  // The folder itself, or the nearest parent that exists: the one the call's create_directories starts from.
  std::error_code ec;
  while (!fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  if (!fs::is_directory(p, ec))
    throw IoError(path + ": cannot create the folder: " + p.string() + " is not a folder (" + what + ")");
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    throw IoError(path + ": cannot write into " + p.string() + ": " + std::strerror(errno) + " (" + what + ")");
}

OutputFile::OutputFile(const std::string& path) : path_(path) {
  const fs::path target = resolve_target(path, "");
  check_target(target, path, "");
  target_ = target.string();
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_transaction) {
      // Every file the call writes, also one whose name it derives (rfcorr-eval --csv PREFIX), is checked
      // against the files the call reads.
      for (const auto& c : g_paths)
        if (!c.output && !c.path.empty() && same_file(c.path, path))
          throw UsageError(path + ": is also the input " + c.flag + " " + c.path +
                           ": an output cannot also be an input (or another output) of the same call");
      for (const auto& t : g_targets)
        if (same_file(t, target_))
          throw UsageError(path + ": written twice by the same call (two outputs name the same file)");
      g_targets.push_back(target_);
    }
    const fs::path dir = target.parent_path();
    temp_ = (dir / (temporary_stem(target_) + ".tmp." + std::to_string(::getpid()) + "." +
                    std::to_string(g_counter++))).string();
  }
  remove_stale_temporaries(target);
  slot_ = claim_slot(temp_);
}

OutputFile::OutputFile(OutputFile&& o) noexcept
    : path_(std::move(o.path_)), target_(std::move(o.target_)), temp_(std::move(o.temp_)), slot_(o.slot_), done_(o.done_) {
  o.slot_ = -1;
  o.done_ = true;
}

OutputFile::~OutputFile() {
  if (done_ || slot_ < 0) return;
  ::unlink(temp_.c_str());
  release_slot(slot_);
}

namespace {
std::atomic<int> g_immediate{0};
}  // namespace

ImmediateOutputs::ImmediateOutputs() { ++g_immediate; }
ImmediateOutputs::~ImmediateOutputs() { --g_immediate; }

void OutputFile::complete() {
  if (done_) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  done_ = true;
  if (g_transaction && g_immediate.load() == 0) {
    g_slots[slot_].state.store(2, std::memory_order_release);
    g_completed.push_back({slot_, temp_, target_, path_});
    return;
  }
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) {
    ::unlink(temp_.c_str());
    release_slot(slot_);
    throw IoError(path_ + ": cannot move the finished file into place: " + ec.message());
  }
  release_slot(slot_);
}

TextOutput::TextOutput(const std::string& path) : file_(path) {
  errno = 0;
  open(file_.temp(), std::ios::binary | std::ios::trunc);
  if (!is_open()) {
    const int err = errno;
    if (err == ENOSPC || err == EDQUOT) throw IoError(write_failure(path, err));
    throw IoError(path + ": cannot create the file: " + std::strerror(err));
  }
}

void TextOutput::commit() {
  // errno after a failed flush or close is the write's (ENOSPC, EFBIG): the message says which.
  errno = 0;
  flush();
  int err = errno;
  const bool ok = bool(*this);
  close();
  if (err == 0) err = errno;
  if (!ok || fail()) throw IoError(write_failure(file_.path(), err));
  file_.complete();
}

void write_file(const std::string& path, const std::string& data) {
  OutputFile out(path);
  errno = 0;
  std::FILE* f = std::fopen(out.temp().c_str(), "wb");
  if (!f) {
    const int err = errno;
    if (err == ENOSPC || err == EDQUOT) throw IoError(write_failure(path, err));
    throw IoError(path + ": cannot create the file: " + std::strerror(err));
  }
  const bool written = std::fwrite(data.data(), 1, data.size(), f) == data.size();
  int err = written ? 0 : errno;
  const bool flushed = std::fflush(f) == 0;
  if (err == 0 && !flushed) err = errno;
  const bool closed = std::fclose(f) == 0;
  if (err == 0 && !closed) err = errno;
  if (!written || !flushed || !closed) throw IoError(write_failure(path, err));
  out.complete();
}

bool write_file_if_changed(const std::string& path, const std::string& data) {
  {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::ostringstream now;
      now << in.rdbuf();
      if (in.good() || in.eof())
        if (now.str() == data) return false;
    }
  }
  write_file(path, data);
  return true;
}

std::vector<CallPath> call_paths_by_flag(const std::vector<std::pair<std::string, std::string>>& paths) {
  std::vector<CallPath> out;
  for (const auto& [flag, path] : paths) out.push_back({flag, path, flag.rfind("--out", 0) == 0});
  return out;
}

OutputTransaction::OutputTransaction(std::vector<std::pair<std::string, std::string>> paths)
    : OutputTransaction(call_paths_by_flag(paths)) {}

OutputTransaction::OutputTransaction(std::vector<CallPath> paths) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_transaction) throw Error(ExitCode::kInternal, "an output transaction is already open");
  g_transaction = true;
  g_paths = std::move(paths);
  g_targets.clear();
  g_completed.clear();
  for (int i = 0; i < 3; ++i) {
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_die;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    ::sigaction(kSignals[i], &sa, &g_previous[i]);
    // A signal the process was started with ignored (nohup, a background job) stays ignored.
    if (g_previous[i].sa_handler == SIG_IGN) ::sigaction(kSignals[i], &g_previous[i], nullptr);
  }
  // A file-size limit (ulimit -f) is a full disk: with SIGXFSZ ignored the write fails with EFBIG, which the
  // writers report, instead of the signal killing the process with its temporaries left behind.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGXFSZ, &ignore, &g_previous_xfsz);
}

OutputTransaction::~OutputTransaction() {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const auto& c : g_completed) {
    ::unlink(c.temp.c_str());
    release_slot(c.slot);
  }
  g_completed.clear();
  g_paths.clear();
  g_targets.clear();
  g_transaction = false;
  for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &g_previous[i], nullptr);
  ::sigaction(SIGXFSZ, &g_previous_xfsz, nullptr);
}

void OutputTransaction::commit() {
  std::lock_guard<std::mutex> lock(g_mutex);
  while (!g_completed.empty()) {
    const Completed c = g_completed.front();
    std::error_code ec;
    fs::rename(c.temp, c.target, ec);
    if (ec) throw IoError(c.path + ": cannot move the finished file into place: " + ec.message());
    release_slot(c.slot);
    g_completed.erase(g_completed.begin());
  }
}

namespace {
std::atomic<bool> g_force{false};
}

void set_force_size(bool force) { g_force = force; }

std::uint64_t max_output_bytes() {
  if (g_force) return UINT64_MAX;
  double gb = 8;
  if (const char* e = std::getenv("RFCORR_MAX_OUTPUT_GB")) {
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    if (end != e && std::isfinite(v) && v > 0) gb = v;
  }
  return std::uint64_t(gb * 1e9);
}

void check_output_size(double bytes, const std::string& what, const std::string& options) {
  if (!(bytes <= double(max_output_bytes()))) {
    std::ostringstream m;
    m.precision(3);
    m << what << " would take " << bytes / 1e9 << " GB, above the limit of " << double(max_output_bytes()) / 1e9
      << " GB (" << (options.empty() ? "" : "lower " + options + ", ")
      << "set RFCORR_MAX_OUTPUT_GB to raise the limit, or pass --force)";
    throw UsageError(m.str());
  }
}

}  // namespace rfcorr::io
