// The matrix of a sparse linear system (the PPE, A p = B) in compressed rows, and a builder that
// assembles it row by row straight into that layout: at 1e6 rows this beats collecting triplets
// and calling Eigen's setFromTriplets, which sorts and copies everything twice.
#pragma once

#include <Eigen/SparseCore>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sluice {

// Row-major CSR of a square matrix: row i holds column[k], value[k] for
// k in [row_start[i], row_start[i + 1]), with columns increasing within a row.
struct SparseSystem {
  std::vector<std::int64_t> row_start;  // n_rows + 1 entries
  std::vector<int> column;
  std::vector<double> value;

  std::size_t n_rows() const { return row_start.empty() ? 0 : row_start.size() - 1; }
};

// Appends rows in order: begin_row(), add(column, value) any number of times, end_row().
// Entries of one row may come in any column order; repeated columns are summed, as when
// several pair terms of the SPH operators land on the same neighbour.
class SparseSystemBuilder {
 public:
  explicit SparseSystemBuilder(int n_rows, std::int64_t n_nonzeros_hint = 0) : n_rows_(n_rows) {
    if (n_rows < 0) throw std::invalid_argument("SparseSystemBuilder: negative number of rows");
    system_.row_start.reserve(static_cast<std::size_t>(n_rows) + 1);
    system_.row_start.push_back(0);
    system_.column.reserve(static_cast<std::size_t>(n_nonzeros_hint));
    system_.value.reserve(static_cast<std::size_t>(n_nonzeros_hint));
  }

  void begin_row() {
    if (in_row_) throw std::logic_error("SparseSystemBuilder: begin_row() inside an open row");
    if (static_cast<int>(system_.n_rows()) == n_rows_) {
      throw std::logic_error("SparseSystemBuilder: more than " + std::to_string(n_rows_) + " rows");
    }
    in_row_ = true;
    row_.clear();
  }

  void add(int column, double value) {
    if (!in_row_) throw std::logic_error("SparseSystemBuilder: add() outside a row");
    if (column < 0 || column >= n_rows_) {
      throw std::out_of_range("SparseSystemBuilder: column " + std::to_string(column) +
                              " outside [0, " + std::to_string(n_rows_) + ")");
    }
    row_.emplace_back(column, value);
  }

  void end_row() {
    if (!in_row_) throw std::logic_error("SparseSystemBuilder: end_row() without begin_row()");
    in_row_ = false;
    // Stable, so duplicates are summed in the order they were added, as setFromTriplets does.
    std::stable_sort(row_.begin(), row_.end(),
                     [](const auto& l, const auto& r) { return l.first < r.first; });
    for (std::size_t k = 0; k < row_.size();) {
      const int c = row_[k].first;
      double sum = 0.0;
      for (; k < row_.size() && row_[k].first == c; ++k) sum += row_[k].second;
      system_.column.push_back(c);
      system_.value.push_back(sum);
    }
    system_.row_start.push_back(static_cast<std::int64_t>(system_.column.size()));
  }

  // The assembled system; the builder is left empty.
  SparseSystem finish() {
    if (in_row_ || static_cast<int>(system_.n_rows()) != n_rows_) {
      throw std::logic_error("SparseSystemBuilder: finish() after " +
                             std::to_string(system_.n_rows()) + " complete rows of " +
                             std::to_string(n_rows_));
    }
    return std::exchange(system_, {});
  }

 private:
  int n_rows_;
  bool in_row_ = false;
  std::vector<std::pair<int, double>> row_;
  SparseSystem system_;
};

// Eigen's view of a SparseSystem, for the solvers. An Eigen::Map needs one index type for row
// starts and columns, so a Map<const SparseMatrix<double, RowMajor, std::int64_t>> cannot be laid
// over int columns. This is a partial copy instead: the n_rows + 1 row starts are narrowed to int
// (checked) and the columns and values are mapped in place, so the nonzeros are never copied.
// It points into the system, which must outlive it; it cannot be copied or moved for the same
// reason (the map points into its own row starts).
class EigenCsrView {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

  explicit EigenCsrView(const SparseSystem& system)
      : row_start_(narrowed_row_start(system)),
        matrix_(static_cast<Eigen::Index>(row_start_.size() - 1),
                static_cast<Eigen::Index>(row_start_.size() - 1),
                static_cast<Eigen::Index>(row_start_.back()), row_start_.data(),
                system.column.data(), system.value.data()) {}
  EigenCsrView(const EigenCsrView&) = delete;
  EigenCsrView& operator=(const EigenCsrView&) = delete;

  const Eigen::Map<const Matrix>& matrix() const { return matrix_; }

 private:
  static std::vector<int> narrowed_row_start(const SparseSystem& system) {
    if (system.row_start.empty()) return {0};
    if (system.row_start.back() > std::numeric_limits<int>::max()) {
      throw std::length_error("EigenCsrView: " + std::to_string(system.row_start.back()) +
                              " nonzeros do not fit Eigen's int indices");
    }
    return std::vector<int>(system.row_start.begin(), system.row_start.end());
  }

  std::vector<int> row_start_;
  Eigen::Map<const Matrix> matrix_;
};

inline EigenCsrView eigen_view(const SparseSystem& system) { return EigenCsrView(system); }

}  // namespace sluice
