// The library's layers link downward only (ARCHITECTURE.md). Each folder src/afsim/<layer>/ is
// the CMake target afsim_<layer>, declared with the layers it links (CMakeLists.txt,
// afsim_layer(... DEPENDS ...)); CMake writes that graph to generated/afsim_layers.txt. This test
// reads the graph and fails when a file of src/afsim/<from>/ includes "afsim/<to>/..." for a
// layer <to> that afsim_<from> does not link, directly or through a lower layer: an arrow up, or
// sideways between peers (rhythm, solver and analysis each link the model alone). The graph
// itself must be a DAG that names every folder, so a new folder needs its afsim_layer line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using LayerGraph = std::map<std::string, std::set<std::string>>;  // layer -> layers it links

/// Lines "layer: dep dep ..." ('#' starts a comment line).
LayerGraph parse_graph(std::istream& in) {
  LayerGraph g;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      ADD_FAILURE() << "layer graph: no ':' in \"" << line << "\"";
      continue;
    }
    auto& deps = g[line.substr(0, colon)];
    std::istringstream rest(line.substr(colon + 1));
    for (std::string d; rest >> d;) deps.insert(d);
  }
  return g;
}

LayerGraph read_graph() {
  std::ifstream in(AFSIM_LAYER_GRAPH);
  EXPECT_TRUE(in) << "cannot read " << AFSIM_LAYER_GRAPH;
  return parse_graph(in);
}

/// Every layer reachable from `layer` through the links, without `layer` itself unless a
/// cycle leads back to it.
std::set<std::string> reachable(const LayerGraph& g, const std::string& layer) {
  std::set<std::string> seen;
  std::function<void(const std::string&)> visit = [&](const std::string& l) {
    const auto it = g.find(l);
    if (it == g.end()) return;
    for (const auto& d : it->second)
      if (seen.insert(d).second) visit(d);
  };
  visit(layer);
  return seen;
}

/// The layer named by an `#include "afsim/<layer>/..."` line, or "" for any other line.
/// (String search rather than std::regex: GCC 12 warns inside <regex> at -O1.)
std::string included_layer(const std::string& line) {
  const auto hash = line.find_first_not_of(" \t");
  if (hash == std::string::npos || line[hash] != '#') return {};
  const auto quote = line.find("\"afsim/", hash);
  if (quote == std::string::npos || line.find("include", hash) > quote) return {};
  const auto begin = quote + 7, slash = line.find('/', begin);
  if (slash == std::string::npos) return {};  // "afsim/version.hpp": generated, not a layer
  return line.substr(begin, slash - begin);
}

/// "<file>:<line> includes afsim/<to>/ ..." for every include of `root`/<layer>/ that the
/// graph does not allow; an unknown folder is reported too.
std::vector<std::string> violations(const fs::path& root, const LayerGraph& g) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const auto ext = e.path().extension();
    if (ext != ".hpp" && ext != ".cpp") continue;
    const fs::path rel = fs::relative(e.path(), root);
    const std::string from = rel.begin()->string();
    if (!g.count(from)) {
      out.push_back(rel.generic_string() + ": folder '" + from +
                    "' is no layer of the graph (add afsim_layer(" + from +
                    " DEPENDS ...) to CMakeLists.txt)");
      continue;
    }
    const auto allowed = reachable(g, from);
    std::ifstream in(e.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      const std::string to = included_layer(line);
      if (to.empty() || to == from || !g.count(to)) continue;
      if (!allowed.count(to))
        out.push_back(rel.generic_string() + ":" + std::to_string(n) + " includes afsim/" + to +
                      "/, but afsim_" + from + " does not link afsim_" + to);
    }
  }
  return out;
}

TEST(Layers, NoFileIncludesALayerItsTargetDoesNotLink) {
  const auto g = read_graph();
  ASSERT_GE(g.size(), 9u);
  for (const auto& v : violations(fs::path(AFSIM_SOURCE_DIR) / "src" / "afsim", g))
    ADD_FAILURE() << "src/afsim/" << v << " (ARCHITECTURE.md: layers link downward only)";
}

TEST(Layers, TheGraphIsADagOverEveryFolderWithTheModelAtTheBottom) {
  const auto g = read_graph();
  std::set<std::string> dirs, layers;
  for (const auto& e : fs::directory_iterator(fs::path(AFSIM_SOURCE_DIR) / "src" / "afsim"))
    if (e.is_directory()) dirs.insert(e.path().filename().string());
  for (const auto& [layer, deps] : g) {
    layers.insert(layer);
    for (const auto& d : deps) EXPECT_TRUE(g.count(d)) << layer << " links unknown layer " << d;
    EXPECT_FALSE(reachable(g, layer).count(layer)) << "layer " << layer << " is in a cycle";
  }
  EXPECT_EQ(dirs, layers);
  EXPECT_TRUE(g.at("model").empty());
  // The three layers on the model are independent of each other (brief, ARCHITECTURE.md).
  for (const std::string l : {"rhythm", "solver", "analysis"})
    EXPECT_EQ(g.at(l), std::set<std::string>{"model"}) << l;
}

// The check itself, on a planted tree: it must see an upward and a sideways include and accept
// a transitive downward one.
TEST(Layers, ThePlantedUpwardAndSidewaysIncludesAreFound) {
  std::istringstream graph(
      "# comment\nmodel:\nrhythm: model\nsolver: model\n"
      "simulation: rhythm solver\n");
  const auto g = parse_graph(graph);
  const fs::path root = fs::path(::testing::TempDir()) / "afsim-planted-layers";
  fs::remove_all(root);
  const auto plant = [&](const std::string& file, const std::string& text) {
    fs::create_directories((root / file).parent_path());
    std::ofstream(root / file) << text;
  };
  plant("model/a.hpp", "#pragma once\n#include \"afsim/model/b.hpp\"\n");
  plant("model/up.cpp", "#include <vector>\n  #  include \"afsim/simulation/run.hpp\"\n");
  plant("rhythm/side.hpp",
        "// #include \"afsim/solver/x.hpp\" in a comment is no include\n"
        "#include \"afsim/solver/x.hpp\"\n");
  plant("simulation/down.cpp", "#include \"afsim/model/a.hpp\"\n#include \"afsim/version.hpp\"\n");
  plant("unranked/z.cpp", "int z;\n");
  auto v = violations(root, g);
  std::sort(v.begin(), v.end());
  const std::vector<std::string> expected = {
      "model/up.cpp:2 includes afsim/simulation/, but afsim_model does not link afsim_simulation",
      "rhythm/side.hpp:2 includes afsim/solver/, but afsim_rhythm does not link afsim_solver",
      "unranked/z.cpp: folder 'unranked' is no layer of the graph (add afsim_layer(unranked "
      "DEPENDS ...) to CMakeLists.txt)"};
  EXPECT_EQ(v, expected);
  fs::remove_all(root);
}

}  // namespace
