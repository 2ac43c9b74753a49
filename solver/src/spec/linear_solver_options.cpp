// The names a scene gives the linear solvers and preconditioners; see linear_solver_options.hpp.
#include "linear_solver_options.hpp"

#include <array>
#include <stdexcept>

namespace sluice {
namespace {

struct SolverKindEntry {
  LinearSolverKind kind;
  std::string_view name;
};

constexpr std::array kSolverKinds{
    SolverKindEntry{LinearSolverKind::bicgstab, "bicgstab"},
    SolverKindEntry{LinearSolverKind::direct, "direct"},
};

struct PreconditionerEntry {
  PreconditionerKind kind;
  std::string_view name;
};

constexpr std::array kPreconditioners{
    PreconditionerEntry{PreconditionerKind::jacobi, "jacobi"},
    PreconditionerEntry{PreconditionerKind::ilut, "ilut"},
    PreconditionerEntry{PreconditionerKind::boomeramg, "boomeramg"},
    PreconditionerEntry{PreconditionerKind::automatic, "auto"},
};

template <class Entries>
auto parse_kind(const Entries& entries, const std::string& name, std::string_view what) {
  std::string known;
  for (const auto& entry : entries) {
    if (name == entry.name) return entry.kind;
    known += (known.empty() ? "\"" : ", \"") + std::string(entry.name) + "\"";
  }
  throw std::invalid_argument("unknown " + std::string(what) + " \"" + name +
                              "\"; known: " + known);
}

}  // namespace

LinearSolverKind linear_solver_kind(const std::string& name) {
  return parse_kind(kSolverKinds, name, "linear solver");
}

PreconditionerKind preconditioner_kind(const std::string& name) {
  return parse_kind(kPreconditioners, name, "preconditioner");
}

std::string_view preconditioner_name(PreconditionerKind kind) {
  for (const auto& entry : kPreconditioners) {
    if (entry.kind == kind) return entry.name;
  }
  throw std::invalid_argument("unknown preconditioner kind " +
                              std::to_string(static_cast<int>(kind)));
}

}  // namespace sluice
