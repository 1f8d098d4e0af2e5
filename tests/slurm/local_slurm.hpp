#pragma once
// A throwaway single-node Slurm cluster on localhost for tests (Debian 12's slurm-wlm 22.05 and
// munge): munged, slurmctld and slurmd run in the foreground as children of the test process, in
// a private folder under $TMPDIR (or /tmp), on two free TCP ports, with a fresh munge key, so
// several clusters (ctest -j, other checkouts) never meet. They are stopped by their process ids
// (never by name); PR_SET_PDEATHSIG kills them should the test process itself die, and the test
// process is the child subreaper of everything they leave behind (slurmstepd, job processes), which
// stop() kills and reaps by pid.
//
// The configuration is the smallest that works in a container without systemd or writable cgroups:
// proctrack/linuxproc (job processes found through /proc parent links; no cgroup), task/none,
// jobacct_gather/none, accounting_storage/none (so no sacct: job states come from scontrol, kept
// for MinJobAge = 600 s after the end), select/cons_tres with CR_Core on one node that has this
// machine's sockets, cores and threads (slurmd -C), SlurmUser = SlurmdUser = the current user (no
// root needed: jobs run as the user who runs the test).
#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace softik::test {

namespace fs = std::filesystem;

// One job or array task as scontrol shows it.
struct SlurmJob {
  std::string id;         // "12" or, for an array task, "12_3"
  std::string state;      // JobState: PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, ...
  int exit_code = -1;     // ExitCode=A:S -> A (the batch script's exit status)
  int signal = 0;         //                -> S (the signal that ended it, 0 if none)
  bool ended() const;     // a final state (COMPLETED, FAILED, CANCELLED, TIMEOUT, ...)
};

class LocalSlurm {
 public:
  // Starts the daemons in a new folder and waits (<= timeout_s) until sinfo shows the node idle.
  // nullptr when that fails; *why_not then says why (missing program, a daemon's last log lines).
  static std::unique_ptr<LocalSlurm> start(std::string* why_not, double timeout_s = 30.0);
  ~LocalSlurm();  // stop()
  LocalSlurm(const LocalSlurm&) = delete;
  LocalSlurm& operator=(const LocalSlurm&) = delete;

  // "SLURM_CONF='<folder>/slurm.conf'": put it before sbatch, squeue, scancel, scontrol.
  std::string env() const;
  int cpus() const { return cpus_; }
  const fs::path& folder() const { return dir_; }

  // Every job and array task with this job id (an array's tasks each, pending ones split or not).
  std::vector<SlurmJob> jobs(const std::string& job_id) const;
  // Polls (every 0.2 s, <= timeout_s) until every task of the job has ended; its tasks then.
  // An empty vector on timeout.
  std::vector<SlurmJob> wait_ended(const std::string& job_id, double timeout_s) const;

  // Cancels every job, waits (<= 20 s) for them to leave, stops slurmd, slurmctld and munged
  // (SIGTERM, then SIGKILL after 10 s), kills and reaps what they left behind, copies the daemons'
  // logs to `keep_logs` (when set) and removes the folder. Idempotent.
  void stop();
  // Where stop() copies the daemons' logs (slurmctld.log, slurmd.log, munged.log).
  void keep_logs_in(const fs::path& dir) { keep_logs_ = dir; }

 private:
  LocalSlurm() = default;
  struct Daemon {
    std::string name;
    pid_t pid = -1;
    bool reaped = false;
  };
  bool spawn(const std::string& name, const std::vector<std::string>& argv, std::string* why_not);
  std::string dead_daemon() const;  // the name of a daemon that exited, or ""
  void stop_daemon(Daemon& d);
  void reap_adopted_zombies();      // reap exited adopted children (and note exited daemons)
  void reap_adopted();              // kill and reap the children we adopted as subreaper

  fs::path dir_;
  fs::path keep_logs_;
  int cpus_ = 1;
  std::vector<Daemon> daemons_;     // started in order munged, slurmctld, slurmd
  bool stopped_ = false;
};

// Runs a shell command; its exit code (-1 when it was killed by a signal) and stdout.
struct ShellResult {
  int code = -1;
  std::string out;
};
ShellResult run_shell(const std::string& command);

}  // namespace softik::test
