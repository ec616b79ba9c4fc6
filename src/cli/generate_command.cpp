// multiarm generate gantry-row --count N [--seed S] [--bed-length L] [--out FILE.yaml]
//   Writes a generated scene (scene/gantry_row.hpp: N gantries on one pair of rails over one bed)
//   to FILE.yaml and the gantry's URDF to robots/STEM.urdf beside it (the folder is created when
//   missing); default FILE: gantry_row_N.yaml in the current folder. Both outputs are checked
//   before either is written, and each is written whole. Prints one line naming the files.
// Bad input (count outside 2..64, a bed too short for the count, an --out that is not a writable
// .yaml file): one line on stderr, exit 2.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/scene/gantry_row.hpp"

namespace multiarm::cli {

namespace {

namespace fs = std::filesystem;

struct GantryRowArgs {
  int count = 0;
  std::uint32_t seed = 1;
  double bed_length = 0.0;
  bool bed_given = false;
  std::string out;
};

int runGantryRow(const GantryRowArgs& a) {
  const std::string out = a.out.empty() ? "gantry_row_" + std::to_string(a.count) + ".yaml" : a.out;
  const fs::path path(out);
  const std::string ext = path.extension().string();
  if (ext != ".yaml" && ext != ".yml")
    throw Error("--out: the scene file must end in .yaml or .yml (value: '" + out + "')");
  const std::string stem = path.stem().string();
  if (stem.empty() || stem.front() == '.') throw Error("--out: the scene file needs a name (value: '" + out + "')");

  scene::GantryRowRequest request;
  request.count = a.count;
  request.seed = a.seed;
  if (a.bed_given) request.bed_length = a.bed_length;
  request.name = stem;
  request.urdf_path = "robots/" + stem + ".urdf";
  const scene::GantryRow row = scene::generateGantryRow(request);  // bad count / bed: before any file

  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  io::checkOutputPath(out, "--out");
  const fs::path robots = folder / "robots";
  std::error_code ec;
  if (fs::exists(robots, ec) && !fs::is_directory(robots, ec))
    throw Error("--out: '" + robots.string() + "' exists and is not a folder (the URDF goes there)");
  fs::create_directories(robots, ec);
  if (ec) throw Error("--out: cannot create the folder '" + robots.string() + "' for the URDF: " + ec.message());
  const std::string urdf = (robots / (stem + ".urdf")).string();
  io::checkOutputPath(urdf, "--out (its URDF)");
  io::writeFileAtomically(urdf, row.urdf);
  io::writeFileAtomically(out, row.scene_yaml);
  std::cout << "wrote " << out << " (" << a.count << " gantries, bed " << row.bed_length << " m) and " << urdf << "\n";
  return 0;
}

}  // namespace

Run addGenerateCommand(CLI::App& app) {
  auto a = std::make_shared<GantryRowArgs>();
  CLI::App* cmd = app.add_subcommand("generate", "generate a scene (one kind: gantry-row)");
  cmd->require_subcommand(1);
  CLI::App* row = cmd->add_subcommand(
      "gantry-row",
      "N gantries sharing one pair of rails over one long bed (neighbours can never pass each other), with "
      "problems in which each gantry's goal lies in ground a neighbour occupies at the start");
  row->footer("Writes FILE.yaml and robots/STEM.urdf beside it. Bad input: one line, exit 2.");
  row->add_option("--count", a->count, "number of gantries, 2..64")->required();
  row->add_option("--seed", a->seed, "draws the tools' positions and the durations: same seed, same file")
      ->capture_default_str();
  row->add_option("--bed-length", a->bed_length,
                  "bed (and rail) length [m]; default 3 m per gantry, at least 2 m per gantry");
  row->add_option("--out", a->out, "scene file (.yaml); default gantry_row_N.yaml in the current folder");
  return [a, row] {
    GantryRowArgs args = *a;
    args.bed_given = row->count("--bed-length") > 0;
    return runGantryRow(args);
  };
}

}  // namespace multiarm::cli
