#include "parallel/petsc_runtime.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallel/petsc_check.hpp"

namespace bdem {
namespace {

int saved_argc = 0;
char** saved_argv = nullptr;

// PETSc's default handler prints a traceback on stderr and leaves only a code; ours keeps the
// first message of the chain so that the exception can say what went wrong.
std::string last_petsc_error;
PetscErrorCode keep_message(MPI_Comm, int, const char* func, const char*, PetscErrorCode n,
                            PetscErrorType p, const char* mess, void*) {
  if (p == PETSC_ERROR_INITIAL)
    last_petsc_error = std::string(mess ? mess : "") + " (in " + (func ? func : "?") + ")";
  return n;
}

// One PETSc (and MPI) start per process, finished at exit. A program that initialised PETSc
// itself keeps ownership of the finalisation.
class Runtime {
public:
  Runtime() {
    PetscBool already = PETSC_FALSE;
    PetscInitialized(&already);
    if (already) return;
    // The process keeps its own signal handling (sanitizers, core dumps); PETSc's handler would
    // turn a crash into a PETSc error message.
    PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr);
    PetscErrorCode e = saved_argv ? PetscInitialize(&saved_argc, &saved_argv, nullptr, nullptr)
                                  : PetscInitializeNoArguments();
    if (e) throw std::runtime_error("PetscInitialize failed with error " + std::to_string(e));
    owned_ = true;
    PetscPushErrorHandler(keep_message, nullptr);
  }
  ~Runtime() {
    PetscBool done = PETSC_FALSE;
    PetscFinalized(&done);
    if (owned_ && !done) PetscFinalize();
  }
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

private:
  bool owned_ = false;
};

} // namespace

void petsc_check(PetscErrorCode e, const char* what) {
  if (e == 0) return;
  std::string text = last_petsc_error;
  if (text.empty()) {
    const char* generic = nullptr;
    PetscErrorMessage(e, &generic, nullptr);
    text = generic ? generic : "unknown error";
  }
  last_petsc_error.clear();
  throw std::runtime_error(std::string("PETSc ") + what + ": " + text);
}

bool petsc_alive() {
  PetscBool init = PETSC_FALSE, done = PETSC_FALSE;
  PetscInitialized(&init);
  PetscFinalized(&done);
  return init && !done;
}

// Only the program's name: bdem's own arguments (--set, --out, ...) would otherwise enter PETSc's
// options database as options nobody uses, and a PETSc option on bdem's command line is refused
// by its parser anyway (--petsc carries them).
void petsc_remember_args(int argc, char** argv) {
  saved_argc = argc > 0 ? 1 : 0;
  saved_argv = argv;
}

void petsc_ensure_initialized() {
  static Runtime runtime;
}

void petsc_insert_options(const std::string& options) {
  petsc_ensure_initialized();
  petsc_check(PetscOptionsInsertString(nullptr, options.c_str()), "options");
  // PETSc starts its event log only for a -log_view it saw at PetscInitialize; one given later
  // (--petsc, a case's solver.petsc) found no log at PetscFinalize: an empty file on one rank,
  // an abort under mpirun.
  PetscBool log_view = PETSC_FALSE, active = PETSC_FALSE;
  petsc_check(PetscOptionsHasName(nullptr, nullptr, "-log_view", &log_view), "options");
  petsc_check(PetscLogIsActive(&active), "PetscLogIsActive");
  if (log_view && !active) petsc_check(PetscLogDefaultBegin(), "PetscLogDefaultBegin");
}

std::vector<std::string> petsc_unused_options() {
  if (!petsc_alive()) return {};
  // Read only when PETSc finishes (or starts): not unused, just not yet looked at.
  for (const char* late : {"-options_left", "-log_view", "-log_view_memory", "-log_view_gpu_time",
                           "-log_all", "-log_trace", "-memory_view", "-malloc_dump", "-malloc_view",
                           "-malloc_debug", "-objects_dump", "-help"}) {
    PetscBool set = PETSC_FALSE;
    petsc_check(PetscOptionsHasName(nullptr, nullptr, late, &set), "options");
  }
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  petsc_check(PetscOptionsLeftGet(nullptr, &n, &names, &values), "PetscOptionsLeftGet");
  std::vector<std::string> unused;
  for (PetscInt k = 0; k < n; ++k)
    unused.push_back(std::string("-") + names[k] +
                     (values[k] && *values[k] ? std::string(" ") + values[k] : std::string()));
  petsc_check(PetscOptionsLeftRestore(nullptr, &n, &names, &values), "PetscOptionsLeftRestore");
  return unused;
}

void petsc_clear_option(const std::string& name) {
  petsc_ensure_initialized();
  petsc_check(PetscOptionsClearValue(nullptr, name.c_str()), "options");
}

// MPI is up (PETSc started it) and not yet finished.
static bool mpi_running() {
  int init = 0, done = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&done);
  return init && !done;
}

// The launcher's variables let a process know its rank before MPI starts (PETSc starts MPI only
// when a case asks for it), so the output policy is the same before and after.
static int launcher_value(std::initializer_list<const char*> vars, int fallback) {
  for (const char* var : vars)
    if (const char* v = std::getenv(var)) {
      char* end = nullptr;
      const long n = std::strtol(v, &end, 10);
      if (end != v && *end == '\0' && n >= 0) return static_cast<int>(n);
    }
  return fallback;
}

bool is_output_rank() {
  return mpi_world_rank() == 0;
}

int mpi_world_rank() {
  if (mpi_running()) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank;
  }
  return launcher_value({"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}, 0);
}

int mpi_world_size() {
  if (mpi_running()) {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }
  const int size = launcher_value({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}, 1);
  return size > 0 ? size : 1;
}

// Under a launcher with several ranks MPI must be up before ranks can agree on anything; a
// reduction that ran before PETSc started would silently keep this rank's own value.
static bool mpi_up() {
  if (mpi_running()) return true;
  if (mpi_world_size() < 2) return false;
  petsc_ensure_initialized();
  return true;
}

void mpi_sum(double* values, int n) {
  if (mpi_up()) MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

void mpi_max(double* values, int n) {
  if (mpi_up()) MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
}

void mpi_abort_others(int status) {
  if (!mpi_running() || mpi_world_size() < 2) return;
  std::fflush(stdout);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, status);
}

std::vector<double> mpi_allgather(double value) {
  if (!mpi_up()) return {value};
  std::vector<double> all(mpi_world_size());
  MPI_Allgather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
  return all;
}

std::vector<double> mpi_allgather(const std::vector<double>& values) {
  if (!mpi_up()) return values;
  const int n = static_cast<int>(values.size());
  std::vector<double> all(static_cast<std::size_t>(n) * mpi_world_size());
  MPI_Allgather(values.data(), n, MPI_DOUBLE, all.data(), n, MPI_DOUBLE, MPI_COMM_WORLD);
  return all;
}

std::vector<double> mpi_allgatherv(const std::vector<double>& values) {
  if (!mpi_up()) return values;
  const int ranks = mpi_world_size(), mine = static_cast<int>(values.size());
  std::vector<int> count(ranks), start(ranks + 1, 0);
  MPI_Allgather(&mine, 1, MPI_INT, count.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 0; r < ranks; ++r)
    start[r + 1] = start[r] + count[r];
  std::vector<double> all(start[ranks]);
  MPI_Allgatherv(values.data(), mine, MPI_DOUBLE, all.data(), count.data(), start.data(),
                 MPI_DOUBLE, MPI_COMM_WORLD);
  return all;
}

namespace {
// The model's collective steps over MPI_COMM_WORLD.
class MpiExchange final : public Exchange {
public:
  int rank() const override { return mpi_world_rank(); }
  int ranks() const override { return mpi_world_size(); }
  void sum(double* v, int n) override {
    MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  }
  void max(double* v, int n) override {
    MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  }
  std::vector<double> allgather(double value) override { return mpi_allgather(value); }
  std::vector<std::vector<double>> alltoallv(const std::vector<std::vector<double>>& to) override {
    const int ranks = this->ranks();
    std::vector<int> send_count(ranks), recv_count(ranks), send_at(ranks + 1, 0),
        recv_at(ranks + 1, 0);
    for (int q = 0; q < ranks; ++q)
      send_count[q] = counted(to[q].size());
    MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int q = 0; q < ranks; ++q) {
      send_at[q + 1] = counted(static_cast<std::size_t>(send_at[q]) + send_count[q]);
      recv_at[q + 1] = counted(static_cast<std::size_t>(recv_at[q]) + recv_count[q]);
    }
    std::vector<double> send(static_cast<std::size_t>(send_at[ranks]));
    for (int q = 0; q < ranks; ++q)
      std::copy(to[q].begin(), to[q].end(), send.begin() + send_at[q]);
    std::vector<double> recv(static_cast<std::size_t>(recv_at[ranks]));
    MPI_Alltoallv(send.data(), send_count.data(), send_at.data(), MPI_DOUBLE, recv.data(),
                  recv_count.data(), recv_at.data(), MPI_DOUBLE, MPI_COMM_WORLD);
    std::vector<std::vector<double>> from(ranks);
    for (int q = 0; q < ranks; ++q)
      from[q].assign(recv.begin() + recv_at[q], recv.begin() + recv_at[q + 1]);
    return from;
  }
  std::vector<double> sendrecv(int dest, const std::vector<double>& send, int source) override {
    const int to = dest >= 0 ? dest : MPI_PROC_NULL, from = source >= 0 ? source : MPI_PROC_NULL;
    long long out = static_cast<long long>(send.size()), in = 0;
    MPI_Sendrecv(&out, 1, MPI_LONG_LONG, to, 0, &in, 1, MPI_LONG_LONG, from, 0, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
    std::vector<double> recv(source >= 0 ? static_cast<std::size_t>(in) : 0);
    MPI_Sendrecv(send.data(), dest >= 0 ? counted(send.size()) : 0, MPI_DOUBLE, to, 1, recv.data(),
                 counted(recv.size()), MPI_DOUBLE, from, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return recv;
  }

private:
  // MPI counts are ints: 2^31 doubles (16 GiB) in one message is past any rank's memory here,
  // but a count that wrapped would be silent garbage.
  static int counted(std::size_t n) {
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::runtime_error("MPI message of " + std::to_string(n) +
                               " values: more than one call can carry");
    return static_cast<int>(n);
  }
};
} // namespace

Exchange& mpi_exchange() {
  if (!mpi_up()) {
    static OneRank alone;
    return alone;
  }
  static MpiExchange world;
  return world;
}

} // namespace bdem
