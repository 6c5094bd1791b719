// softservo-sim-node2 CONFIG [--set K=V]... [--ns NS] [--command-timeout S]
//                    [--plugin-path DIR]... [--track]
//
// The simulated world of a normal pipeline file (its [world], [camera] and
// [[robots]]) as a ROS 2 node on DDS, so a host in another process — or on
// another machine (ROS_DOMAIN_ID, CYCLONEDDS_URI) — drives it through
// ros2.camera and ros2.velocity, and any ROS 2 tool sees it. The command
// line, the pipeline and the world's loop are sim_node_core's, shared with
// softservo-sim-node (ROS 1); dds_world_server.cpp is the DDS side.
#include "dds_world_server.hpp"
#include "node_command.hpp"

int main(int argc, char** argv) {
  using namespace softservo::sim_node;
  const auto& quit = install_quit_handlers();
  NodeCommand node;
  if (const int rc = load_node_command(argc, argv, "softservo-sim-node2", node); rc >= 0) return rc;
  return serve_dds(node.pipeline, node.options, quit);
}
