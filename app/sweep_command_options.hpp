#pragma once
// What afsim sweep and afsim sensitivity share as commands that run their cases as a sweep
// (sweep/sweep_runner.hpp) into a directory that --resume finishes: the options --out, --resume
// and --threads, and the command that keeps the finished cases on an interrupt.
#include <iostream>
#include <memory>
#include <string>

#include "command_guard.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace afsim::app {

/// Registers --out DIR, --resume DIR (`resume_help`) and --threads N (`threads_help`, then the
/// defaults) on `cmd`, in this order, into `st`'s fields out, resume and threads; returns the
/// --threads option (whether it was given decides the threads per MPI rank).
template <class St>
CLI::Option* add_sweep_run_options(CLI::App* cmd, St& st, const std::string& resume_help,
                                   const std::string& threads_help) {
  cmd->add_option("--out", st.out, "Output directory (created if missing)");
  cmd->add_option("--resume", st.resume, resume_help)->check(CLI::ExistingDirectory);
  return cmd
      ->add_option("--threads", st.threads,
                   threads_help + " (default: all cores; under mpirun: per rank, default 1)")
      ->check(whole_number_in(1, kMaxThreads));
}

/// The command `afsim <name>` of `st` (its execute(), threads_given, resume, out), guarded
/// (command_guard.hpp); unlike afsim run, an interrupt keeps the finished cases, which are what
/// --resume needs, and says how to finish the run (exit 130).
template <class St>
Command sweep_run_command(CLI::App* cmd, std::shared_ptr<St> st, CLI::Option* threads,
                          const std::string& name) {
  return {cmd, [st, threads, name] {
            st->threads_given = threads->count() > 0;
            return guarded([&] {
              try {
                return st->execute();
              } catch (const Interrupted&) {
                const std::string dir = st->resume ? *st->resume : st->out;
                std::cerr << "afsim: interrupted; the finished cases are kept in " << dir
                          << "/cases: afsim " << name << " --resume " << dir
                          << " finishes the run\n";
                return int{kInterrupted};
              }
            });
          }};
}

}  // namespace afsim::app
