// The reproduction package on disk (reproduction.hpp): results.json, report.md and the figures of
// scripts/figures.py, written all or nothing through io::StagedDirectory.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "g4motion/experiments/reproduction.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/files.hpp"

namespace g4motion::experiments {

namespace fs = std::filesystem;

std::string find_script(const std::string& name) {
  if (const char* src = std::getenv("G4MOTION_SOURCE_DIR"); src && *src)
    return (fs::path(src) / "scripts" / name).string();
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // <prefix>/bin/g4motion → <prefix>/share/g4motion/scripts/NAME.
    fs::path prefix = exe.parent_path();
    for (const auto& part : fs::path(G4MOTION_INSTALLED_BIN_DIR)) {
      (void)part;
      prefix = prefix.parent_path();
    }
    candidates.push_back(prefix / G4MOTION_INSTALLED_SCRIPTS_DIR / name);
  }
  candidates.push_back(fs::path(G4MOTION_BUILT_FROM_SOURCE_DIR) / "scripts" / name);
  candidates.push_back(fs::path("scripts") / name);
  for (const fs::path& c : candidates)
    if (fs::is_regular_file(c, ec)) return c.string();
  return candidates.back().string();  // missing everywhere: the error names ./scripts/NAME
}

std::string default_figures_script() { return find_script("figures.py"); }

void check_figures_prerequisites(const std::string& script) {
  if (!fs::exists("/usr/bin/python3"))
    throw io::IoError("--figures needs /usr/bin/python3, which is missing; nothing written");
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    throw io::IoError(
        "--figures needs matplotlib for /usr/bin/python3 (apt-get install python3-matplotlib); "
        "nothing "
        "written");
  if (!fs::exists(script))
    throw io::IoError("the figures script '" + script +
                      "' is missing (set G4MOTION_SOURCE_DIR or --script); nothing written");
}

std::vector<std::string> run_figures_script(const std::string& script,
                                            const std::string& results_json,
                                            const std::string& figures_dir,
                                            const io::Json& results) {
  const std::string cmd =
      "/usr/bin/python3 '" + script + "' '" + results_json + "' '" + figures_dir + "'";
  if (std::system(cmd.c_str()) != 0)
    throw io::IoError("the figures script failed: " + cmd + "; nothing written");
  std::vector<std::string> pngs;
  for (const auto& [name, _] : results["examples"].items()) {
    const fs::path p = fs::path(figures_dir) / (name + ".png");
    if (!fs::exists(p))
      throw io::IoError("the figures script did not write " + p.filename().string() +
                        "; nothing written");
    pngs.push_back(name + ".png");
  }
  // The figures of the extensions beyond the paper (each names its own file).
  if (results.contains("extensions"))
    for (const auto& [key, ext] : results["extensions"].items()) {
      if (!ext.contains("figure") || !ext["figure"].is_string()) continue;
      const std::string png = ext["figure"].get<std::string>();
      if (!fs::exists(fs::path(figures_dir) / png))
        throw io::IoError("the figures script did not write " + png + " (extension " + key +
                          "); nothing written");
      pngs.push_back(png);
    }
  return pngs;
}

WrittenPackage write_reproduction_package(const ReproductionResult& package, const std::string& dir,
                                          const std::optional<std::string>& figures_script) {
  if (figures_script) check_figures_prerequisites(*figures_script);
  io::StagedDirectory stage(dir, ".reproduce-staging-");
  stage.create_directory("figures");
  stage.write("results.json", results_text(package.results));
  stage.write("report.md", package.report);
  WrittenPackage written;
  std::vector<std::string> files;
  if (figures_script) {
    written.figures = run_figures_script(*figures_script, stage.staged_path("results.json"),
                                         stage.staged_path("figures"), package.results);
    for (const std::string& png : written.figures) files.push_back("figures/" + png);
  }
  files.push_back("results.json");
  files.push_back("report.md");
  stage.commit(files);
  written.results_path = stage.final_path("results.json");
  written.report_path = stage.final_path("report.md");
  written.figures_dir = stage.final_path("figures");
  return written;
}

}  // namespace g4motion::experiments
