// afsim: command-line front end over the afsim library.
#include <csignal>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/version.hpp"
#include "commands.hpp"

namespace {
extern "C" void on_signal(int) { afsim::app::cancel_flag().store(true); }

/// CLI11's message, except for an option given more than once: "--hr: At Most 1 required but
/// received 2" becomes "--hr: given 2 times; give it once" (with the list form of --hr).
std::string plain_message(const CLI::ParseError& e) {
  std::string m = e.what();
  constexpr std::string_view kTooMany = "At Most 1 required but received ";
  const auto at = m.find(kTooMany);
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) == nullptr || at == std::string::npos)
    return m;
  const std::string times = m.substr(at + kTooMany.size());
  std::string out = m.substr(0, at) + "given " + times + " times; give it once";
  if (m.starts_with("--hr:")) out += " (afsim study and compare take a list: --hr 50,70)";
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Past the file-size limit (ulimit -f) write(2) then fails with EFBIG, which afsim reports
  // as the file it could not write (exit 2) and cleans up after, instead of being killed.
  std::signal(SIGXFSZ, SIG_IGN);

  CLI::App app{
      "afsim: lumped-parameter simulator of the human circulation in atrial fibrillation and "
      "sinus rhythm (reimplementation of Anselmino et al. 2015, PLoS ONE 10(3): e0119868)"};
  app.set_version_flag("--version", std::string("afsim ") + afsim::version_text());
  app.require_subcommand(0, 1);
  // Every option shows its default in --help (subcommands inherit the option defaults).
  app.option_defaults()->always_capture_default();
  app.footer(
      "Exit codes: 0 ok, 1 simulation failure, 2 usage or input error, 130 interrupted.\n"
      "Run 'afsim <command> --help' for the options of a command.");
  const std::vector<afsim::app::Command> commands = {
      afsim::app::add_run_command(app),         afsim::app::add_study_command(app),
      afsim::app::add_compare_command(app),     afsim::app::add_params_command(app),
      afsim::app::add_presets_command(app),     afsim::app::add_sweep_command(app),
      afsim::app::add_sensitivity_command(app), afsim::app::add_calibrate_command(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    // One line, whatever the option's value holds (--preset $'a\nb').
    std::cerr << "afsim: error: " << afsim::printable_in_message(plain_message(e))
              << " (see afsim --help)\n";
    return afsim::app::kInputError;
  }
  for (const auto& command : commands)
    if (command.cli->parsed()) return command.run();
  std::cerr << "afsim: error: a command is required: run, study, compare, sweep, sensitivity, "
               "calibrate, params or presets (see afsim --help)\n";
  return afsim::app::kInputError;
}
