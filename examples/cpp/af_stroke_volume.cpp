// A short AF case through the installed afsim library: the paper's AF preset at a heart rate
// given on the command line (default 75 bpm), 200 collected beats, seed 1; prints the stroke
// volume's mean and beat-to-beat SD, as `afsim run --hr HR --beats 200 --seed 1` writes them to
// summary.json.
#include <afsim/analysis/index_catalog.hpp>
#include <afsim/input/config_loader.hpp>
#include <afsim/simulation/run.hpp>
#include <afsim/version.hpp>
#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  try {
    afsim::ConfigRequest request;
    request.preset = "anselmino2015-af";
    request.overrides = {"rhythm.hr_bpm = " + std::string(argc > 1 ? argv[1] : "75.0"),
                         "simulation.beats = 200", "simulation.seed = 1"};
    const afsim::Parameters p = afsim::load_parameters(request);  // validated as the CLI does
    const afsim::RunSummary s = afsim::run_simulation(p);
    const auto& sv = s.indexes[static_cast<std::size_t>(afsim::Index::SV)];
    std::printf("afsim %s: AF at %g bpm, %lld beats: SV %.6g +- %.6g ml\n",
                afsim::version_text().c_str(), p.rhythm.hr_bpm, static_cast<long long>(s.beats),
                sv.mean, sv.sd);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "af_stroke_volume: %s\n", e.what());
    return 1;
  }
}
