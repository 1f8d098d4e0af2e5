// A single-node Slurm cluster for tests; see local_slurm.hpp.
// Sections: [programs] [configuration] [keeper] [shell] [cluster] [jobs]
#include "local_slurm.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

namespace softik::test {
namespace {

using Clock = std::chrono::steady_clock;

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string last_lines(const fs::path& file, int n) {
  std::istringstream in(read_text(file));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string out;
  for (std::size_t i = lines.size() > static_cast<std::size_t>(n) ? lines.size() - n : 0;
       i < lines.size(); ++i)
    out += "    " + lines[i] + "\n";
  return out;
}

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// [programs] --------------------------------------------------------------------------------

// A program in PATH, /usr/sbin or /sbin (daemons live in sbin, which a user's PATH may lack).
std::string find_program(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/sbin";
  std::istringstream dirs(path);
  for (std::string d; std::getline(dirs, d, ':');) {
    if (d.empty()) continue;
    const fs::path p = fs::path(d) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

// Two distinct free TCP ports on 127.0.0.1 (bound to port 0, then released).
bool free_ports(int* a, int* b) {
  int fds[2] = {-1, -1};
  int ports[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    fds[i] = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    socklen_t len = sizeof addr;
    if (fds[i] < 0 || ::bind(fds[i], reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
        ::getsockname(fds[i], reinterpret_cast<sockaddr*>(&addr), &len) != 0)
      break;
    ports[i] = ntohs(addr.sin_port);
  }
  for (int fd : fds)
    if (fd >= 0) ::close(fd);
  *a = ports[0];
  *b = ports[1];
  return ports[0] > 0 && ports[1] > 0;
}

// [configuration] ---------------------------------------------------------------------------

// This machine's node line from `slurmd -C` ("CPUs=2 Boards=1 SocketsPerBoard=1 ..."), without
// NodeName, RealMemory (the default 1 MB never drains the node) and the UpTime line.
std::string node_hardware(const std::string& slurmd, int* cpus) {
  const ShellResult r = run_shell(shell_quote(slurmd) + " -C 2>/dev/null");
  std::istringstream in(r.out);
  std::string token, hw;
  *cpus = 1;
  while (in >> token) {
    if (token.rfind("UpTime=", 0) == 0) break;
    for (const char* key :
         {"CPUs=", "Boards=", "SocketsPerBoard=", "CoresPerSocket=", "ThreadsPerCore="})
      if (token.rfind(key, 0) == 0) hw += " " + token;
    if (token.rfind("CPUs=", 0) == 0) *cpus = std::max(1, std::atoi(token.c_str() + 5));
  }
  if (hw.empty()) hw = " CPUs=" + std::to_string(std::max(1u, std::thread::hardware_concurrency()));
  return hw;
}

std::string slurm_conf(const fs::path& dir, const std::string& user, int ctld_port, int slurmd_port,
                       const std::string& hardware) {
  const std::string d = dir.string();
  std::ostringstream c;
  c << "# written by tests/slurm/local_slurm.cpp: one node on localhost, no cgroups, no accounting\n"
    << "ClusterName=softik" << ::getpid() << "\n"
    << "SlurmctldHost=localhost(127.0.0.1)\n"
    << "SlurmctldPort=" << ctld_port << "\nSlurmdPort=" << slurmd_port << "\n"
    << "SlurmUser=" << user << "\nSlurmdUser=" << user << "\n"
    << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << d << "/munge.socket\n"
    << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
    << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
    << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d
    << "/slurmd.log\n"
    // Containers: no systemd, cgroups read-only or absent
    << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n"
    << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\n"
    << "MpiDefault=none\nSwitchType=switch/none\n"
    << "SchedulerType=sched/builtin\nSelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
    // A cancelled task's processes get SIGKILL 2 s after SIGTERM (default 30 s); finished jobs stay
    // visible to scontrol for 10 minutes (the test's lifetime)
    << "KillWait=2\nMinJobAge=600\nReturnToService=2\nInactiveLimit=0\nSlurmdTimeout=300\n"
    << "NodeName=localnode NodeHostname=localhost NodeAddr=127.0.0.1" << hardware
    << " State=UNKNOWN\n"
    << "PartitionName=local Nodes=localnode Default=YES MaxTime=INFINITE State=UP\n";
  return c.str();
}

std::string user_name() {
  const passwd* pw = ::getpwuid(::geteuid());
  return pw ? pw->pw_name : std::to_string(::geteuid());
}

// [keeper] ----------------------------------------------------------------------------------

// The keeper process: starts the daemons, reports "ready" (or why not) on `status`, then waits
// until `control` reaches EOF (the test process closed it or died) or a signal asks it to stop,
// and stops everything. Never returns.
class Keeper {
 public:
  Keeper(fs::path dir, fs::path keep_logs, std::map<std::string, std::string> programs)
      : dir_(std::move(dir)), keep_logs_(std::move(keep_logs)), prog_(std::move(programs)) {}
  [[noreturn]] void run(int control, int status, double timeout_s);

 private:
  struct Daemon {
    std::string name;
    pid_t pid = -1;
    bool exited = false;
  };
  bool start_daemons(double timeout_s, std::string* why_not);
  bool spawn(const std::string& name, const std::vector<std::string>& argv, std::string* why_not);
  void reap();                        // exited children (noting daemons that exited)
  std::string exited_daemon() const;  // a daemon's name, or ""
  void stop_daemon(Daemon& d);
  void kill_adopted();  // what the daemons left behind: our other children
  void stop();
  std::string env() const { return "SLURM_CONF=" + shell_quote((dir_ / "slurm.conf").string()); }

  fs::path dir_, keep_logs_;
  std::map<std::string, std::string> prog_;
  std::vector<Daemon> daemons_;  // started in order munged, slurmctld, slurmd
};

volatile sig_atomic_t g_keeper_stop = 0;
void on_keeper_signal(int) { g_keeper_stop = 1; }

void Keeper::run(int control, int status, double timeout_s) {
  // Our own process group (a terminal's ^C to the test does not stop us before we clean up), and
  // handlers rather than SIG_IGN (the daemons get default dispositions back at exec)
  ::setpgid(0, 0);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::signal(sig, on_keeper_signal);
  ::signal(SIGPIPE, SIG_IGN);
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
  std::string why_not;
  const bool ok = start_daemons(timeout_s, &why_not);
  const std::string reply = ok ? "ready\n" : "error " + why_not;
  if (::write(status, reply.data(), reply.size()) < 0) {
  }
  ::close(status);
  while (ok && !g_keeper_stop) {
    pollfd p{control, POLLIN, 0};
    if (::poll(&p, 1, 200) > 0) {
      char buf[64];
      if (::read(control, buf, sizeof buf) <= 0) break;  // EOF: stop() or the test process died
    }
    reap();
  }
  stop();
  ::_exit(0);
}

bool Keeper::start_daemons(double timeout_s, std::string* why_not) {
  const std::string d = dir_.string();
  const fs::path conf = dir_ / "slurm.conf";
  auto seconds_since = [](Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (!spawn("munged",
             {prog_["munged"], "--foreground", "--socket=" + d + "/munge.socket",
              "--key-file=" + d + "/munge.key", "--pid-file=" + d + "/munged.pid",
              "--seed-file=" + d + "/munged.seed", "--log-file=" + d + "/munged.log"},
             why_not))
    return false;
  // munged takes requests once its socket exists
  std::error_code ec;
  for (const auto t0 = Clock::now(); !fs::exists(dir_ / "munge.socket", ec); sleep_s(0.05)) {
    reap();
    if (!exited_daemon().empty() || seconds_since(t0) > timeout_s) {
      *why_not = "munged did not start:\n" + last_lines(dir_ / "munged.out", 10) +
                 last_lines(dir_ / "munged.log", 10);
      return false;
    }
  }
  if (!spawn("slurmctld", {prog_["slurmctld"], "-D", "-f", conf.string()}, why_not) ||
      !spawn("slurmd", {prog_["slurmd"], "-D", "-N", "localnode", "-f", conf.string()}, why_not))
    return false;
  for (const auto t0 = Clock::now();; sleep_s(0.1)) {
    reap();
    if (const std::string dead = exited_daemon(); !dead.empty()) {
      *why_not = dead + " exited at start:\n" + last_lines(dir_ / (dead + ".out"), 10) +
                 last_lines(dir_ / (dead + ".log"), 10);
      return false;
    }
    std::string state =
        run_shell(env() + " " + shell_quote(prog_["sinfo"]) + " -h -o %T 2>/dev/null").out;
    while (!state.empty() && std::isspace(static_cast<unsigned char>(state.back())))
      state.pop_back();
    if (state == "idle") return true;
    if (seconds_since(t0) > timeout_s) {
      *why_not = "the node is not idle after " + std::to_string(static_cast<int>(timeout_s)) +
                 " s (sinfo: '" + state + "'):\n" + last_lines(dir_ / "slurmctld.log", 10) +
                 last_lines(dir_ / "slurmd.log", 10);
      return false;
    }
  }
}

// fork + exec with stdout/stderr into <dir>/<name>.out; the child dies with the keeper.
bool Keeper::spawn(const std::string& name, const std::vector<std::string>& argv,
                   std::string* why_not) {
  const std::string out = (dir_ / (name + ".out")).string();
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t keeper = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    *why_not = "fork failed: " + std::string(std::strerror(errno));
    return false;
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != keeper) ::_exit(127);  // the keeper died before prctl
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDONLY);
    if (fd < 0 || null < 0) ::_exit(127);
    ::dup2(null, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  daemons_.push_back({name, pid, false});
  return true;
}

void Keeper::reap() {
  int status = 0;
  for (pid_t pid; (pid = ::waitpid(-1, &status, WNOHANG)) > 0;)
    for (auto& d : daemons_)
      if (d.pid == pid) d.exited = true;
}

std::string Keeper::exited_daemon() const {
  for (const auto& d : daemons_)
    if (d.exited) return d.name;
  return "";
}

void Keeper::stop_daemon(Daemon& d) {
  if (d.exited) return;
  ::kill(d.pid, SIGTERM);
  for (const auto t0 = Clock::now();
       std::chrono::duration<double>(Clock::now() - t0).count() < 10.0; sleep_s(0.05)) {
    if (::waitpid(d.pid, nullptr, WNOHANG) == d.pid) {
      d.exited = true;
      return;
    }
  }
  ::kill(d.pid, SIGKILL);
  ::waitpid(d.pid, nullptr, 0);
  d.exited = true;
}

// Our children are the daemons and what we adopted as subreaper (slurmstepd, jobs' orphans): with
// the daemons stopped, every child left is the cluster's. Found in /proc/<pid>/stat (field 4 is
// the parent pid); killed and reaped by pid, in rounds (a killed slurmstepd's job becomes ours).
void Keeper::kill_adopted() {
  const pid_t self = ::getpid();
  for (int round = 0; round < 20; ++round) {
    std::vector<pid_t> children;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/proc", ec)) {
      const std::string name = e.path().filename().string();
      if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
      const std::string stat = read_text(e.path() / "stat");
      const auto close = stat.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream rest(stat.substr(close + 1));
      std::string state;
      pid_t ppid = 0;
      rest >> state >> ppid;
      if (ppid == self) children.push_back(static_cast<pid_t>(std::atoi(name.c_str())));
    }
    if (children.empty()) return;
    for (pid_t pid : children) ::kill(pid, SIGKILL);
    for (pid_t pid : children) ::waitpid(pid, nullptr, 0);
  }
}

void Keeper::stop() {
  reap();
  // Jobs first, so slurmstepd ends them and exits on its own
  if (exited_daemon().empty()) {
    run_shell(env() + " scancel --user=" + shell_quote(user_name()) + " >/dev/null 2>&1");
    for (const auto t0 = Clock::now();
         std::chrono::duration<double>(Clock::now() - t0).count() < 20.0; sleep_s(0.2)) {
      const ShellResult q = run_shell(env() + " squeue -h -o %i 2>/dev/null");
      if (q.code != 0 || q.out.find_first_not_of(" \n") == std::string::npos) break;
      reap();
    }
  }
  for (auto it = daemons_.rbegin(); it != daemons_.rend(); ++it)
    stop_daemon(*it);  // slurmd, slurmctld, munged
  kill_adopted();
  std::error_code ec;
  if (!keep_logs_.empty()) {
    fs::create_directories(keep_logs_, ec);
    for (const char* f : {"slurmctld.log", "slurmd.log", "munged.log", "slurmctld.out",
                          "slurmd.out", "munged.out", "slurm.conf"})
      fs::copy_file(dir_ / f, keep_logs_ / f, fs::copy_options::overwrite_existing, ec);
  }
  fs::remove_all(dir_, ec);
}

}  // namespace

// [shell] -----------------------------------------------------------------------------------

ShellResult run_shell(const std::string& command) {
  ShellResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool SlurmJob::ended() const {
  static const std::set<std::string> final_states = {"COMPLETED", "FAILED",    "CANCELLED",
                                                     "TIMEOUT",   "NODE_FAIL", "PREEMPTED",
                                                     "BOOT_FAIL", "DEADLINE",  "OUT_OF_MEMORY"};
  return final_states.count(state) > 0;
}

// [cluster] ---------------------------------------------------------------------------------

std::unique_ptr<LocalSlurm> LocalSlurm::start(const fs::path& keep_logs, std::string* why_not,
                                              double timeout_s) {
  std::map<std::string, std::string> prog;
  for (const char* name :
       {"munged", "slurmctld", "slurmd", "sinfo", "sbatch", "scontrol", "squeue", "scancel"}) {
    prog[name] = find_program(name);
    if (prog[name].empty()) {
      *why_not = std::string(name) +
                 " is not installed (Debian: apt-get install slurm-wlm munge; .ci/packages.txt)";
      return nullptr;
    }
  }
  // A short folder: munged's socket path must fit a sockaddr_un (108 bytes)
  std::string base = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp";
  if (base.size() > 60) base = "/tmp";
  std::string templ = base + "/softik-slurm-XXXXXX";
  if (!::mkdtemp(templ.data())) {
    *why_not = "cannot create a folder under " + base + ": " + std::strerror(errno);
    return nullptr;
  }
  std::unique_ptr<LocalSlurm> s(new LocalSlurm());
  s->dir_ = templ;
  // munged refuses a socket folder that others cannot traverse, and a key others can read
  ::chmod(s->dir_.c_str(), 0755);
  std::error_code ec;
  fs::create_directories(s->dir_ / "state", ec);
  fs::create_directories(s->dir_ / "spool", ec);
  {
    std::random_device rd;
    std::string key(1024, '\0');
    for (char& c : key) c = static_cast<char>(rd() & 0xff);
    const fs::path key_file = s->dir_ / "munge.key";
    std::ofstream(key_file, std::ios::binary) << key;
    ::chmod(key_file.c_str(), 0600);
  }
  int ctld_port = 0, slurmd_port = 0;
  if (!free_ports(&ctld_port, &slurmd_port)) {
    *why_not = "no free TCP ports on 127.0.0.1";
    fs::remove_all(s->dir_, ec);
    return nullptr;
  }
  const std::string hardware = node_hardware(prog["slurmd"], &s->cpus_);
  std::ofstream(s->dir_ / "slurm.conf")
      << slurm_conf(s->dir_, user_name(), ctld_port, slurmd_port, hardware);

  int control[2], status[2];
  if (::pipe2(control, O_CLOEXEC) != 0 || ::pipe2(status, O_CLOEXEC) != 0) {
    *why_not = "pipe failed: " + std::string(std::strerror(errno));
    fs::remove_all(s->dir_, ec);
    return nullptr;
  }
  std::fflush(nullptr);  // the keeper is a copy of this process: nothing buffered twice
  const pid_t keeper = ::fork();
  if (keeper == 0) {
    ::close(control[1]);
    ::close(status[0]);
    Keeper(s->dir_, keep_logs, prog).run(control[0], status[1], timeout_s);
  }
  ::close(control[0]);
  ::close(status[1]);
  if (keeper < 0) {
    ::close(control[1]);
    ::close(status[0]);
    *why_not = "fork failed: " + std::string(std::strerror(errno));
    fs::remove_all(s->dir_, ec);
    return nullptr;
  }
  s->keeper_ = keeper;
  s->keeper_pipe_ = control[1];
  std::string reply;
  char buf[4096];
  for (ssize_t n; (n = ::read(status[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    reply.append(buf, static_cast<std::size_t>(n));
  }
  ::close(status[0]);
  if (reply != "ready\n") {
    *why_not =
        reply.rfind("error ", 0) == 0 ? reply.substr(6) : "the keeper process ended: " + reply;
    return nullptr;  // ~LocalSlurm waits for the keeper, which has cleaned up
  }
  return s;
}

std::string LocalSlurm::env() const {
  return "SLURM_CONF=" + shell_quote((dir_ / "slurm.conf").string());
}

// [jobs] ------------------------------------------------------------------------------------

std::vector<SlurmJob> LocalSlurm::jobs(const std::string& job_id) const {
  const ShellResult r =
      run_shell(env() + " scontrol -o show job " + shell_quote(job_id) + " 2>/dev/null");
  std::vector<SlurmJob> jobs;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    std::map<std::string, std::string> f;
    std::istringstream tokens(line);
    for (std::string t; tokens >> t;)
      if (const auto eq = t.find('='); eq != std::string::npos)
        f.emplace(t.substr(0, eq), t.substr(eq + 1));
    if (!f.count("JobId")) continue;
    SlurmJob j;
    j.id = f.count("ArrayTaskId") ? f["ArrayJobId"] + "_" + f["ArrayTaskId"] : f["JobId"];
    j.state = f["JobState"];
    const std::string ec = f["ExitCode"];
    if (const auto colon = ec.find(':'); colon != std::string::npos) {
      j.exit_code = std::atoi(ec.c_str());
      j.signal = std::atoi(ec.c_str() + colon + 1);
    }
    jobs.push_back(j);
  }
  return jobs;
}

std::vector<SlurmJob> LocalSlurm::wait_ended(const std::string& job_id, double timeout_s) const {
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < timeout_s) {
    const auto tasks = jobs(job_id);
    bool all = !tasks.empty();
    for (const auto& t : tasks) all = all && t.ended();
    if (all) return tasks;
    sleep_s(0.2);
  }
  return {};
}

LocalSlurm::~LocalSlurm() { stop(); }

void LocalSlurm::stop() {
  if (keeper_pipe_ >= 0) ::close(keeper_pipe_);
  keeper_pipe_ = -1;
  if (keeper_ > 0) ::waitpid(keeper_, nullptr, 0);
  keeper_ = -1;
}

}  // namespace softik::test
