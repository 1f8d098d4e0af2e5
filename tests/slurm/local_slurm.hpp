#pragma once
// A throwaway single-node Slurm cluster on localhost for tests (Debian 12's slurm-wlm 22.05 and
// munge): munged, slurmctld and slurmd in a private folder under $TMPDIR (or /tmp), on two free TCP
// ports, with a fresh munge key, so several clusters (ctest -j, other checkouts) never meet.
//
// Lifetime: start() forks a keeper process (its own process group) that starts the daemons as its
// children and is the child subreaper of all they leave behind (slurmd double-forks slurmstepd;
// jobs' orphans). The keeper stops everything, by process id and never by name, when the test
// process closes its end of a pipe: on stop(), and also when the test process dies, however (even
// SIGKILL). It then cancels every job, waits (<= 20 s) for them to leave, sends SIGTERM to slurmd,
// slurmctld and munged (SIGKILL after 10 s), kills and reaps what is left among its children,
// copies the daemons' logs and removes the folder. The daemons also die with the keeper
// (PR_SET_PDEATHSIG).
//
// Configuration: the smallest that works in a container without systemd or writable cgroups:
// proctrack/linuxproc (job processes found through /proc parent links), task/none,
// jobacct_gather/none, accounting_storage/none (so no sacct: job states come from scontrol, kept
// MinJobAge = 600 s after the end), select/cons_tres with CR_Core on one node with this machine's
// boards, sockets, cores and threads (slurmd -C), SlurmUser = SlurmdUser = the current user (no
// root needed: jobs run as the user who runs the test), KillWait = 2 s.
#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace softik::test {

namespace fs = std::filesystem;

// One job or array task as scontrol shows it.
struct SlurmJob {
  std::string id;      // "12" or, for an array task, "12_3"
  std::string state;   // JobState: PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, ...
  int exit_code = -1;  // ExitCode=A:S -> A (the batch script's exit status)
  int signal = 0;      //                -> S (the signal that ended it, 0 if none)
  bool ended() const;  // a final state (COMPLETED, FAILED, CANCELLED, TIMEOUT, ...)
};

class LocalSlurm {
 public:
  // Starts the cluster and waits (<= timeout_s) until sinfo shows the node idle; the daemons' logs
  // go to `keep_logs` when it stops. nullptr when that fails; *why_not then says why (a missing
  // program, a daemon's last log lines).
  static std::unique_ptr<LocalSlurm> start(const fs::path& keep_logs, std::string* why_not,
                                           double timeout_s = 30.0);
  ~LocalSlurm();  // stop()
  LocalSlurm(const LocalSlurm&) = delete;
  LocalSlurm& operator=(const LocalSlurm&) = delete;

  // "SLURM_CONF='<folder>/slurm.conf'": put it before sbatch, squeue, scancel, scontrol.
  std::string env() const;
  int cpus() const { return cpus_; }

  // Every job and array task with this job id (an array's tasks each, or unsplit while pending).
  std::vector<SlurmJob> jobs(const std::string& job_id) const;
  // Polls (every 0.2 s, <= timeout_s) until every task of the job has ended; its tasks then, or an
  // empty vector on timeout.
  std::vector<SlurmJob> wait_ended(const std::string& job_id, double timeout_s) const;

  // Has the keeper stop the cluster (see above) and waits for it. Idempotent.
  void stop();

 private:
  LocalSlurm() = default;
  fs::path dir_;
  int cpus_ = 1;
  pid_t keeper_ = -1;
  int keeper_pipe_ = -1;  // our end; the keeper stops the cluster when it closes
};

// Runs a shell command; its exit code (-1 when it was killed by a signal) and stdout.
struct ShellResult {
  int code = -1;
  std::string out;
};
ShellResult run_shell(const std::string& command);

}  // namespace softik::test
