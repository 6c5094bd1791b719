// softservo-sim-node CONFIG [--set K=V]... [--ns NS] [--command-timeout S]
//                   [--plugin-path DIR]... [--track] [ROS remappings NAME:=VALUE]...
//
// The simulated world of a normal pipeline file (its [world], [camera] and
// [[robots]]) as a ROS 1 node, so a host in another process — or on another
// machine (ROS_MASTER_URI) — drives it through ros.camera and ros.velocity.
// The command line, the pipeline and the world's loop are sim_node_core's,
// shared with softservo-sim-node2 (ROS 2); world_server.cpp is the ROS side.
#include "node_command.hpp"
#include "world_server.hpp"

int main(int argc, char** argv) {
  using namespace softservo::sim_node;
  const auto& quit = install_quit_handlers();
  NodeCommand node;
  if (const int rc = load_node_command(argc, argv, "softservo-sim-node", node); rc >= 0) return rc;
  return serve_ros1(node.pipeline, node.options, quit, argc, argv);
}
