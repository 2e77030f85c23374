#include "cli/cluster_link.h"

#include <memory>

#ifdef FINFORGE_WITH_MPI
#include "cluster/mpi_cluster.h"
#endif

namespace finforge::cli {

#ifdef FINFORGE_WITH_MPI
namespace {
std::unique_ptr<cluster::MpiSession>& session() {
  static std::unique_ptr<cluster::MpiSession> s;
  return s;
}
}  // namespace

int start_cluster(int& argc, char**& argv) {
  if (!cluster::launched_with_several_ranks()) return -1;
  session() = std::make_unique<cluster::MpiSession>(argc, argv);
  if (session()->rank() == 0) return -1;
  const int status = cluster::serve_simulations();
  session().reset();
  return status;
}

void stop_cluster() {
  session().reset();
}

BackendFactory cluster_backend() {
  if (!session() || session()->size() < 2) return {};
  return [](const ExperimentDef& e, const Problem& p) { return cluster::make_mpi_backend(e, p); };
}

int cluster_ranks() {
  return session() ? session()->size() : 1;
}
#else
int start_cluster(int&, char**&) {
  return -1;
}
void stop_cluster() {}
BackendFactory cluster_backend() {
  return {};
}
int cluster_ranks() {
  return 1;
}
#endif

}  // namespace finforge::cli
