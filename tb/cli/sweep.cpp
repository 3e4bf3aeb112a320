// vrsim sweep: every combination of the --set values, each rendered by a child process of
// this binary (`vrsim render ... --stats`), up to --jobs at once; the children's statistics
// become one CSV row a combination, written whole at the end.
#include "tb/cli/sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "model/arch/view.h"
#include "stimuli/atomic_file.h"
#include "stimuli/errors.h"
#include "tb/cli/engine.h"
#include "tb/cli/file_names.h"
#include "tb/cli/params.h"

extern char** environ;

namespace vr {
namespace {

namespace fs = std::filesystem;

// The statistics each row carries, from the child's stats JSON (empty when absent).
const char* const kStatColumns[] = {"cycles",
                                    "sys_cycles",
                                    "warp_cycles",
                                    "ray_cycles",
                                    "frame_time_ms",
                                    "fps",
                                    "ray_passes",
                                    "ray_array_rows",
                                    "ray_array_cols",
                                    "mem_bytes_read",
                                    "mem_accesses_read",
                                    "mem_bytes_written",
                                    "mem_accesses_written",
                                    "samples",
                                    "gates_warp",
                                    "gates_ray",
                                    "chips_warp",
                                    "chips_ray",
                                    "wall_s"};

// The sweep's keys: every parameter with a flag, and n (tb/cli/params.h).
bool isSweepKey(const Setting& s) { return hasFlag(s) || std::string(s.spec.name) == "n"; }

const Setting* findKey(const std::string& name) {
  const Setting* s = findSetting(name);
  return s && isSweepKey(*s) ? s : nullptr;
}

std::string knownKeyList() {
  std::string list;
  for (const Setting& s : settingsTable())
    if (isSweepKey(s)) list += (list.empty() ? "" : ", ") + std::string(s.spec.name);
  return list;
}

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// The shortest decimal text that reads back as v ("45", "60.5", "1e+100").
std::string formatNumber(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

// Check one value of a key (the table's check, the same message as vrsim render's); returns
// it canonical: integers without sign or leading zeros, sets in table order joined by '+',
// reals and choices as given.
std::string checkValue(const Setting& k, const std::string& v) {
  const double x = parseParam(k.spec, v);
  return k.spec.kind == ParamKind::Int || k.spec.kind == ParamKind::Set ? paramText(k.spec, x) : v;
}

// A CSV cell: quoted when it holds a comma, quote or line break.
std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// A stats value as cell text: numbers in their shortest form, null as empty.
std::string cellOf(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_number_unsigned()) return std::to_string(v.get<uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  if (v.is_number_float()) return formatNumber(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// "n=8 ray_width=40": a combination, for messages.
std::string describe(const std::vector<SweepKey>& keys, const std::vector<std::string>& combo) {
  std::string s;
  for (size_t i = 0; i < keys.size(); ++i) s += (i ? " " : "") + keys[i].name + "=" + combo[i];
  return s.empty() ? "(defaults)" : s;
}

// The line of a child's log that says what went wrong: its first "vrsim: " line (without
// the prefix), else its first non-empty line.
std::string firstLogLine(const std::string& path) {
  std::ifstream f(path);
  std::string line, first;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("vrsim: ", 0) == 0) return line.substr(7);
    if (first.empty() && !trim(line).empty()) first = trim(line);
  }
  return first.empty() ? "(no output)" : first;
}

// A fresh temporary folder, removed with everything in it at the end.
struct ScratchFolder {
  std::string path;
  ScratchFolder() {
    std::string tmpl = (fs::temp_directory_path() / "vrsim-sweep-XXXXXX").string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data()))
      throw std::runtime_error("cannot create a temporary folder " + tmpl + ": " +
                               std::strerror(errno));
    path = buf.data();
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
};

// The signal caught while children run (0: none).
volatile sig_atomic_t gSignal = 0;
extern "C" void onSignal(int sig) { gSignal = sig; }

// Catch SIGINT, SIGTERM and SIGHUP (unless ignored) while the sweep runs, so that the
// children are stopped and the temporary folder removed before the signal is raised again.
// No SA_RESTART: a blocked waitpid returns at once.
class SignalCatcher {
 public:
  SignalCatcher() {
    gSignal = 0;
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < kCount; ++i) {
      sigaction(kSignals[i], nullptr, &old_[i]);
      installed_[i] = old_[i].sa_handler != SIG_IGN;
      if (installed_[i]) sigaction(kSignals[i], &sa, nullptr);
    }
  }
  ~SignalCatcher() { restore(); }
  SignalCatcher(const SignalCatcher&) = delete;
  SignalCatcher& operator=(const SignalCatcher&) = delete;
  void restore() {
    for (int i = 0; i < kCount; ++i)
      if (installed_[i]) sigaction(kSignals[i], &old_[i], nullptr);
    std::fill(std::begin(installed_), std::end(installed_), false);
  }

 private:
  static constexpr int kCount = 3;
  static constexpr int kSignals[kCount] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old_[kCount] {};
  bool installed_[kCount] = {};
};

// The running children: started, waited for, and on an early exit stopped and reaped.
class Children {
 public:
  ~Children() { stopAll(); }

  size_t size() const { return running_.size(); }

  // Start exe with argv, stdin from /dev/null, stdout and stderr into logPath.
  void start(size_t index, const std::string& exe, const std::vector<std::string>& args,
             const std::string& logPath) {
    std::vector<char*> argv;
    for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    // Start the child with no blocked signals (caught ones revert to default at exec).
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    pid_t pid = -1;
    int rc = posix_spawn(&pid, exe.c_str(), &fa, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) throw std::runtime_error("cannot run " + exe + ": " + std::strerror(rc));
    running_[pid] = index;
  }

  // Wait until one child ends: its combination's index and wait status; nothing when a
  // signal was caught first.
  std::optional<std::pair<size_t, int>> waitOne() {
    while (!gSignal) {
      // One child: block on it. Several: poll only our own, so no one else's child is reaped.
      for (auto it = running_.begin(); it != running_.end(); ++it) {
        int status = 0;
        pid_t r = waitpid(it->first, &status, running_.size() == 1 ? 0 : WNOHANG);
        if (r == it->first) {
          std::pair<size_t, int> ended{it->second, status};
          running_.erase(it);
          return ended;
        }
        if (r < 0 && errno != EINTR)
          throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
      }
      if (running_.size() > 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return std::nullopt;
  }

  // Stop every child still running and reap it.
  void stopAll() {
    for (auto& [pid, index] : running_) kill(pid, SIGTERM);
    for (auto& [pid, index] : running_) {
      int status;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    running_.clear();
  }

 private:
  std::map<pid_t, size_t> running_;
};

// The progress line, on a terminal only; ended before any message that follows it.
class Progress {
 public:
  explicit Progress(size_t total) : total_(total), shown_(isatty(STDERR_FILENO) == 1) {}
  ~Progress() { end(); }
  void update(size_t done) {
    if (!shown_) return;
    std::fprintf(stderr, "\rsweep: %zu/%zu done", done, total_);
    std::fflush(stderr);
    open_ = true;
  }
  void end() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
  }

 private:
  size_t total_;
  bool shown_, open_ = false;
};

// This binary, for the children.
std::string selfExecutable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec || !fs::exists(p, ec)) return "/proc/self/exe";
  return p.string();
}

// Check every option before any work (InputError naming the problem).
void checkSweepArgs(const SweepArgs& a, const std::vector<SweepKey>& keys) {
  if (keys.empty()) throw InputError("sweep needs at least one --set KEY=V1,V2,...");
  if (a.out.empty()) throw InputError("sweep needs --out FILE.csv");
  Engine e = parseEngine(a.engine);
  parseParam(setting("mode").spec, a.mode);
  checkParam(setting("threshold").spec, a.threshold);
  if (a.jobs < 1 || a.jobs > 64)
    throw InputError("--jobs must lie in 1..64, got " + std::to_string(a.jobs));
  decomposeView(a.theta, a.phi);  // throws for angles out of range
  if (!a.volume.empty()) {
    for (const SweepKey& k : keys)
      if (k.name == "n")
        throw InputError("sweep key 'n' sizes the generated phantom; not with --volume");
    std::error_code ec;
    if (a.volume.rfind("phantom:", 0) != 0 && !fs::is_regular_file(a.volume, ec))
      throw InputError("volume " + a.volume + " does not exist");
  }
  if (lowerExtension(a.out) != ".csv") throw InputError("--out must name a .csv file: " + a.out);
  checkOutputFolder(a.out, "CSV");
  checkEngineBuilt(e, false);
}

}  // namespace

std::string sweepKeyDefault(const std::string& key) {
  const Setting* k = findKey(key);
  return k ? k->defaultText() : "";
}

void addSweepOptions(CLI::App* sweep, SweepArgs& a) {
  // --set and --out are checked by runSweep, so that their absence is one "vrsim: " line.
  sweep->add_option("--set", a.sets,
                    "KEY=V1,V2,...: values of one key to sweep (required; repeat --set for "
                    "more keys). Keys: " +
                        knownKeyList());
  sweep->add_option("--out", a.out, "Output CSV, one row a combination (required)");
  sweep->add_option("--volume", a.volume,
                    "Volume file or phantom:KIND[:N] (default phantom:spheres:N, N the key n)");
  sweep->add_option("--theta", a.theta, "View azimuth in degrees")->capture_default_str();
  sweep->add_option("--phi", a.phi, "View polar angle in degrees")->capture_default_str();
  const Setting &mode = setting("mode"), &threshold = setting("threshold");
  sweep->add_option(mode.spec.flag, a.mode, mode.spec.help)->capture_default_str();
  sweep->add_option(threshold.spec.flag, a.threshold, threshold.spec.help)->capture_default_str();
  sweep->add_option("--engine", a.engine, "cycle | rtl | arch | golden (arch, golden: no cycles)")
      ->capture_default_str();
  sweep->add_option("--jobs", a.jobs, "Combinations run at once, 1..64")->capture_default_str();
}

std::vector<SweepKey> parseSweepSets(const std::vector<std::string>& sets) {
  std::vector<SweepKey> keys;
  for (const std::string& set : sets) {
    // Split KEY=V1,V2,... and check the key.
    size_t eq = set.find('=');
    if (eq == std::string::npos) throw InputError("--set '" + set + "' is not KEY=V1,V2,...");
    std::string name = trim(set.substr(0, eq));
    const Setting* info = findKey(name);
    if (!info) throw InputError("unknown sweep key '" + name + "' (keys: " + knownKeyList() + ")");
    for (const SweepKey& k : keys)
      if (k.name == name) throw InputError("sweep key '" + name + "' is given twice");
    // Check each value.
    SweepKey key{name, {}};
    std::string list = set.substr(eq + 1);
    if (trim(list).empty()) throw InputError("sweep key '" + name + "' has no values");
    size_t start = 0;
    for (;;) {
      size_t comma = list.find(',', start);
      std::string v = trim(list.substr(start, comma == std::string::npos ? comma : comma - start));
      if (v.empty())
        throw InputError("sweep key '" + name + "' has an empty value in '" + set + "'");
      key.values.push_back(checkValue(*info, v));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    keys.push_back(std::move(key));
  }
  return keys;
}

std::vector<std::vector<std::string>> sweepCombinations(const std::vector<SweepKey>& keys) {
  // Count like an odometer, the last key fastest.
  std::vector<std::vector<std::string>> all;
  for (const SweepKey& k : keys)
    if (k.values.empty()) return all;
  std::vector<size_t> digit(keys.size(), 0);
  for (;;) {
    std::vector<std::string> combo;
    for (size_t i = 0; i < keys.size(); ++i) combo.push_back(keys[i].values[digit[i]]);
    all.push_back(std::move(combo));
    size_t i = keys.size();
    while (i > 0 && ++digit[i - 1] == keys[i - 1].values.size()) digit[--i] = 0;
    if (i == 0) return all;
  }
}

std::vector<std::string> renderArgsFor(const SweepArgs& a, const std::vector<SweepKey>& keys,
                                       const std::vector<std::string>& combo,
                                       const std::string& pngPath, const std::string& statsPath) {
  // The volume: the file given, else the phantom of side n.
  std::string n = sweepKeyDefault("n");
  std::vector<std::string> keyFlags;
  for (size_t i = 0; i < keys.size() && i < combo.size(); ++i) {
    const Setting* info = findKey(keys[i].name);
    if (!info) throw InputError("unknown sweep key '" + keys[i].name + "'");
    if (hasFlag(*info)) {
      keyFlags.push_back(info->spec.flag);
      keyFlags.push_back(combo[i]);
    } else if (!a.volume.empty()) {
      throw InputError("sweep key 'n' sizes the generated phantom; not with --volume");
    } else {
      n = combo[i];
    }
  }
  std::string volume = a.volume.empty() ? "phantom:spheres:" + n : a.volume;
  // The view and rendering options, then the swept keys' flags.
  std::vector<std::string> args = {"render",
                                   "--volume",
                                   volume,
                                   "--theta",
                                   formatNumber(a.theta),
                                   "--phi",
                                   formatNumber(a.phi),
                                   "--mode",
                                   a.mode,
                                   "--threshold",
                                   std::to_string(a.threshold),
                                   "--engine",
                                   a.engine,
                                   "--out",
                                   pngPath,
                                   "--stats",
                                   statsPath};
  // A swept key replaces the base's value of its flag (--mode, --threshold), else is added.
  for (size_t i = 0; i < keyFlags.size(); i += 2) {
    auto it = std::find(args.begin(), args.end(), keyFlags[i]);
    if (it != args.end()) {
      *(it + 1) = keyFlags[i + 1];
    } else {
      args.push_back(keyFlags[i]);
      args.push_back(keyFlags[i + 1]);
    }
  }
  return args;
}

namespace {

constexpr int kInterrupted = -1;

// Run every combination and write the CSV: the exit status, or kInterrupted.
int runCombinations(const SweepArgs& a, const std::vector<SweepKey>& keys,
                    const std::vector<std::vector<std::string>>& combos) {
  ScratchFolder tmp;
  const std::string exe = a.self.empty() ? selfExecutable() : a.self;
  auto file = [&](size_t k, const char* ext) { return tmp.path + "/" + std::to_string(k) + ext; };

  // Run the combinations, up to --jobs at once; stop at the first failure.
  std::vector<nlohmann::json> stats(combos.size());
  Children children;
  Progress progress(combos.size());
  size_t next = 0, done = 0;
  progress.update(0);
  while (done < combos.size()) {
    while (next < combos.size() && children.size() < size_t(a.jobs)) {
      std::vector<std::string> argv = {exe};
      std::vector<std::string> rest =
          renderArgsFor(a, keys, combos[next], file(next, ".png"), file(next, ".json"));
      argv.insert(argv.end(), rest.begin(), rest.end());
      children.start(next, exe, argv, file(next, ".log"));
      ++next;
    }
    auto ended = children.waitOne();
    if (!ended || gSignal) return kInterrupted;
    auto [k, status] = *ended;
    const std::string what = describe(keys, combos[k]);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      // Say which combination failed and why, in one line.
      children.stopAll();
      progress.end();
      std::string why = firstLogLine(file(k, ".log"));
      if (WIFEXITED(status) && WEXITSTATUS(status) == 2)
        throw InputError("sweep: " + what + ": " + why);
      std::string how = WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                          : "killed by signal " + std::to_string(WTERMSIG(status)) +
                                                " (" + strsignal(WTERMSIG(status)) + ")";
      std::fprintf(stderr, "vrsim: sweep: %s failed (%s): %s\n", what.c_str(), how.c_str(),
                   why.c_str());
      return 1;
    }
    // Keep its statistics.
    std::ifstream f(file(k, ".json"));
    try {
      if (!f) throw std::runtime_error("no statistics written");
      stats[k] = nlohmann::json::parse(f);
    } catch (const std::exception& e) {
      children.stopAll();
      progress.end();
      std::fprintf(stderr, "vrsim: sweep: %s: cannot read its statistics: %s\n", what.c_str(),
                   e.what());
      return 1;
    }
    progress.update(++done);
  }
  progress.end();
  if (gSignal) return kInterrupted;

  // One row a combination: the keys (image_size 0 resolved), then the statistics.
  std::ostringstream csv;
  for (const SweepKey& k : keys) csv << csvCell(k.name) << ",";
  for (size_t c = 0; c < std::size(kStatColumns); ++c) csv << (c ? "," : "") << kStatColumns[c];
  csv << "\n";
  for (size_t r = 0; r < combos.size(); ++r) {
    const nlohmann::json& s = stats[r];
    auto stat = [&](const char* key) { return s.contains(key) ? s[key] : nlohmann::json(); };
    for (size_t i = 0; i < keys.size(); ++i) {
      std::string v = combos[r][i];
      if (keys[i].name == "image_size" && v == "0") {
        if (s.contains("image_width")) {
          v = cellOf(s["image_width"]);
        } else {
          std::string n = sweepKeyDefault("n");
          for (size_t j = 0; j < keys.size(); ++j)
            if (keys[j].name == "n") n = combos[r][j];
          v = std::to_string(defaultImageSide(std::stoi(n)));
        }
      }
      csv << csvCell(v) << ",";
    }
    // Derive fps from the frame time (or back) when the child gives only one.
    nlohmann::json frameMs = stat("frame_time_ms"), fps = stat("fps");
    if (fps.is_null() && frameMs.is_number() && frameMs.get<double>() > 0)
      fps = 1000.0 / frameMs.get<double>();
    if (frameMs.is_null() && fps.is_number() && fps.get<double>() > 0)
      frameMs = 1000.0 / fps.get<double>();
    for (size_t c = 0; c < std::size(kStatColumns); ++c) {
      std::string col = kStatColumns[c];
      nlohmann::json v = col == "fps" ? fps : col == "frame_time_ms" ? frameMs : stat(col.c_str());
      csv << (c ? "," : "") << csvCell(cellOf(v));
    }
    csv << "\n";
  }
  writeTextFile(a.out, csv.str());
  return 0;
}

}  // namespace

int runSweep(const SweepArgs& a) {
  // Validate everything before any child runs.
  std::vector<SweepKey> keys = parseSweepSets(a.sets);
  checkSweepArgs(a, keys);
  std::vector<std::vector<std::string>> combos = sweepCombinations(keys);

  // Run them; on a signal, everything is cleaned up first, then the signal takes its course.
  SignalCatcher catcher;
  int rc = runCombinations(a, keys, combos);
  if (rc != kInterrupted) return rc;
  int sig = gSignal;
  catcher.restore();
  std::fprintf(stderr, "vrsim: sweep: interrupted (%s)\n", strsignal(sig));
  raise(sig);
  return 128 + sig;
}

}  // namespace vr
