// afsim params and afsim presets: what a parameter set resolves to, and what ships.
#include <iostream>
#include <memory>

#include "afsim/input/config_loader.hpp"
#include "command_guard.hpp"
#include "commands.hpp"
#include "model_options.hpp"

namespace afsim::app {

Command add_params_command(CLI::App& app) {
  auto model = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand("params", "Print the fully resolved parameter set as TOML");
  model->add_to(cmd);
  return {cmd, [model] {
            return guarded([&] {
              std::cout << parameters_to_toml(model->resolve());
              return static_cast<int>(kOk);
            });
          }};
}

Command add_presets_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("presets", "List the shipped presets");
  return {cmd, [] {
            for (const auto& n : preset_names()) std::cout << n << '\n';
            return static_cast<int>(kOk);
          }};
}

}  // namespace afsim::app
