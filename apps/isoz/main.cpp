// isoz: progressive compression of isosurfaces and OpenVDB level sets.
#include <iostream>

#include <cstring>
#include <string>

#include "command.h"
#ifdef ISOZ_HUGE_PAGES
#include "huge_pages.h"
#endif
#include "isoz/core/format/byte_io.h"
#include "isoz/version.h"
#include "parse_error_text.h"
#include "tools_module.h"

int main(int argc, char** argv) {
#ifdef ISOZ_HUGE_PAGES
  isoz::cli::runWithHugePages(argv);
#endif
  CLI::App app{"isoz " + isoz::versionString() +
               ": progressive isosurface compression (Lee, Desbrun & Schroeder 2003).\n"
               "Any prefix of an .isoz file decodes to a watertight surface; the whole file to a manifold\n"
               "mesh with the topology of the input.\n\n"
               "Examples:\n"
               "  isoz encode bonsai_256x256x256_uint8.raw.gz --iso 60 -o bonsai.isoz\n"
               "  isoz encode bunny.vdb -o bunny.isoz          (level set: iso 0, inside below)\n"
               "  isoz encode horse.ply.gz -o horse.isoz       (mesh, scan-converted at 256)\n"
               "  isoz info bonsai.isoz --json\n"};
  app.require_subcommand(1);
  // decode, info and stats run without the tools module (tools_module.h);
  // anything else (other commands, --help, --version) loads it first.
  const bool light = argc > 1 && (std::strcmp(argv[1], "decode") == 0 || std::strcmp(argv[1], "info") == 0 ||
                                  std::strcmp(argv[1], "stats") == 0);
  const isoz::cli::ToolsModule* tools = nullptr;
  if (!light) {
    std::string why;
    tools = isoz::cli::findToolsModule(&why);
    if (!tools) {
      std::cerr << "isoz: error: " << why << "\n";
      return 1;
    }
    app.set_version_flag("--version", "isoz " + isoz::versionString() + " (bitstream " + isoz::formatVersionString() +
                                          "; " + tools->dependencyVersions() + ")");
  }
  isoz::cli::CommandRegistry registry(app);
  if (tools) tools->addEncodeCommand(registry);
  isoz::cli::addInfoCommand(registry);
  isoz::cli::addDecodeCommand(registry);
  isoz::cli::addStatsCommand(registry);
  if (tools) {
    tools->addDistanceCommand(registry);
    tools->addRdCommand(registry);
    tools->addRenderCommand(registry);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" of status 0: CLI11 prints them. Any
    // other (an unknown option, a value a ->check refuses) follows the rule of
    // every isoz error: one line "isoz: error: ...", exit status 1.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "isoz: error: " << isoz::cli::parseErrorText(e.what()) << "\n";
    return 1;
  }
  try {
    return registry.runParsed();
  } catch (const isoz::FormatError& e) {
    std::cerr << "isoz: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "isoz: error: " << e.what() << "\n";
    return 1;
  }
}
