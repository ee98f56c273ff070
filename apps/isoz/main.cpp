// isoz: progressive compression of isosurfaces and OpenVDB level sets.
#include <iostream>

#include "command.h"
#include "isoz/core/format/byte_io.h"
#include "isoz/version.h"

int main(int argc, char** argv) {
  CLI::App app{
      "isoz " + isoz::versionString() +
      ": progressive isosurface compression (Lee, Desbrun & Schroeder 2003).\n"
      "Any prefix of an .isoz file decodes to a watertight surface; the whole file to a manifold\n"
      "mesh with the topology of the input.\n\n"
      "Examples:\n"
      "  isoz encode bonsai_256x256x256_uint8.raw.gz --iso 60 -o bonsai.isoz\n"
      "  isoz encode bunny.vdb -o bunny.isoz          (level set: iso 0, inside below)\n"
      "  isoz encode horse.ply.gz -o horse.isoz       (mesh, scan-converted at 256)\n"
      "  isoz info bonsai.isoz --json\n"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "isoz " + isoz::versionString() + " (bitstream " + isoz::formatVersionString() +
                                        "; " + isoz::dependencyVersions() + ")");
  isoz::cli::CommandRegistry registry(app);
  isoz::cli::addEncodeCommand(registry);
  isoz::cli::addInfoCommand(registry);
  isoz::cli::addDecodeCommand(registry);
  isoz::cli::addStatsCommand(registry);
  isoz::cli::addDistanceCommand(registry);
  isoz::cli::addRdCommand(registry);
  isoz::cli::addRenderCommand(registry);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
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
