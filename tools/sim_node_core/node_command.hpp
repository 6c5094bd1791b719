// The command line both simulation nodes take, and the pipeline it loads:
//
//   PROGRAM CONFIG [--set KEY=VALUE]... [--ns NS] [--command-timeout S]
//           [--plugin-path DIR]... [--track] [NAME:=VALUE]...
//
// (NAME:=VALUE are ROS remappings, left to the middleware.) The whole file
// is validated and built; the node serves its [world], [camera] and
// [[robots]]. A file without a [world] serves its robots alone (e.g. `mock`).
#pragma once

#include "cli/load.hpp"
#include "world_loop.hpp"

namespace softservo::sim_node {

struct NodeCommand {
  host::LoadedPipeline loaded;
  host::Pipeline pipeline;
  ServerOptions options;
};

// Parses argv and builds the pipeline into `out`. Returns -1 to go on, or
// the exit code after printing one `error:` line (2: usage, configuration).
int load_node_command(int argc, char** argv, const char* program, NodeCommand& out);

// SIGINT and SIGTERM set the returned flag (and the host's stop request).
const std::atomic<bool>& install_quit_handlers();

}  // namespace softservo::sim_node
