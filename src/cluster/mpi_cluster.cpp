#include "cluster/mpi_cluster.h"

#include <mpi.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace finforge::cluster {
namespace {

enum Tag : int { kProblem = 1, kWork = 2, kResult = 3, kStop = 4 };

std::vector<long>& rank_counts() {
  static std::vector<long> counts;
  return counts;
}

std::vector<double> encode_result(double index, const Evaluation& e) {
  std::vector<double> out = {index, e.valid ? 1.0 : 0.0, e.fitness, static_cast<double>(e.objectives.size())};
  out.insert(out.end(), e.objectives.begin(), e.objectives.end());
  return out;
}

Evaluation decode_result(const std::vector<double>& in) {
  Evaluation e(in.at(2), in.at(1) != 0.0);
  const auto n = static_cast<std::size_t>(in.at(3));
  e.objectives.assign(in.begin() + 4, in.begin() + 4 + static_cast<std::ptrdiff_t>(n));
  return e;
}

std::vector<double> receive_doubles(int source, int tag, MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_DOUBLE, &count);
  std::vector<double> buffer(static_cast<std::size_t>(count));
  MPI_Recv(buffer.data(), count, MPI_DOUBLE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return buffer;
}

void send_work(int worker, std::size_t index, const Genes& genes) {
  std::vector<double> message = {static_cast<double>(index)};
  message.insert(message.end(), genes.begin(), genes.end());
  MPI_Send(message.data(), static_cast<int>(message.size()), MPI_DOUBLE, worker, kWork, MPI_COMM_WORLD);
}

// Deals the genomes over the workers, one at a time each, and computes on rank 0 between messages.
void deal(const Problem& problem, int size, const std::vector<const Genes*>& genomes,
          std::vector<Evaluation>& results) {
  std::vector<long>& counts = rank_counts();
  counts.assign(static_cast<std::size_t>(size), 0);
  std::size_t next = 0, done = 0;
  // Two genomes in flight per worker: the next one waits in its mailbox while it simulates, so a worker
  // never idles while rank 0 is busy simulating one of its own.
  constexpr int kInFlight = 2;
  for (int round = 0; round < kInFlight; ++round)
    for (int w = 1; w < size && next < genomes.size(); ++w, ++next) send_work(w, next, *genomes[next]);
  while (done < genomes.size()) {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived && next < genomes.size()) {  // nothing back yet: rank 0 takes the next genome itself
      results[next] = problem.evaluate(*genomes[next]);
      ++counts[0];
      ++next;
      ++done;
      continue;
    }
    if (!arrived) MPI_Probe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &status);
    const std::vector<double> result = receive_doubles(status.MPI_SOURCE, kResult, status);
    results[static_cast<std::size_t>(result.at(0))] = decode_result(result);
    ++counts[static_cast<std::size_t>(status.MPI_SOURCE)];
    ++done;
    if (next < genomes.size()) send_work(status.MPI_SOURCE, next, *genomes[next]), ++next;
  }
}

}  // namespace

bool launched_with_several_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name); v != nullptr && std::atoi(v) > 1) return true;
  return false;
}

MpiSession::MpiSession(int& argc, char**& argv) {
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (rank_ == 0)
    for (int w = 1; w < size_; ++w) MPI_Send(nullptr, 0, MPI_DOUBLE, w, kStop, MPI_COMM_WORLD);
  MPI_Finalize();
}

int serve_simulations() {
  std::unique_ptr<FinProblem> problem;
  for (;;) {
    MPI_Status status;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kStop) {
      MPI_Recv(nullptr, 0, MPI_DOUBLE, 0, kStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return 0;
    }
    if (status.MPI_TAG == kProblem) {
      int length = 0;
      MPI_Get_count(&status, MPI_CHAR, &length);
      std::string text(static_cast<std::size_t>(length), '\0');
      MPI_Recv(text.data(), length, MPI_CHAR, 0, kProblem, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      // The experiment with rank 0's database, so that every rank resolves codes in the same catalogue.
      const nlohmann::json message = nlohmann::json::parse(text);
      auto db = std::make_shared<const MaterialDatabase>(
          material_database_from_documents(message.at("database"), "rank 0's database"));
      problem = std::make_unique<FinProblem>(
          experiment_from_json(message.at("experiment"), "rank 0's experiment", std::move(db)));
      continue;
    }
    const std::vector<double> work = receive_doubles(0, kWork, status);
    const Genes genes(work.begin() + 1, work.end());
    const std::vector<double> result = encode_result(work.at(0), problem->evaluate(genes));
    MPI_Send(result.data(), static_cast<int>(result.size()), MPI_DOUBLE, 0, kResult, MPI_COMM_WORLD);
  }
}

ComputeBackend make_mpi_backend(const ExperimentDef& experiment, const Problem& problem) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string text = nlohmann::json{{"experiment", experiment_to_json(experiment)},
                                          {"database", experiment_database(experiment).documents()}}
                               .dump();
  for (int w = 1; w < size; ++w)
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, w, kProblem, MPI_COMM_WORLD);
  return [&problem, size](const std::vector<const Genes*>& genomes, std::vector<Evaluation>& results) {
    deal(problem, size, genomes, results);
  };
}

std::vector<long> simulations_per_rank() {
  return rank_counts();
}

}  // namespace finforge::cluster
