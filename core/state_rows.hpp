#pragma once
// Rows of equal width stored contiguously (one allocation for a whole log instead of one vector
// per row): the simulation logs q, qd, q_d and the pressures in them at every control step.
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "core/status.hpp"

namespace softik::core {

class StateRows {
 public:
  using Row = Eigen::Map<const Eigen::VectorXd>;

  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = Row;
    using difference_type = std::ptrdiff_t;
    using reference = Row;
    using pointer = void;

    const_iterator() = default;
    const_iterator(const StateRows* rows, std::size_t i) : rows_(rows), i_(i) {}
    Row operator*() const { return (*rows_)[i_]; }
    Row operator[](difference_type d) const { return (*rows_)[i_ + static_cast<std::size_t>(d)]; }
    const_iterator& operator++() {
      ++i_;
      return *this;
    }
    const_iterator operator++(int) {
      const_iterator r = *this;
      ++i_;
      return r;
    }
    const_iterator& operator--() {
      --i_;
      return *this;
    }
    const_iterator operator--(int) {
      const_iterator r = *this;
      --i_;
      return r;
    }
    const_iterator& operator+=(difference_type d) {
      i_ += static_cast<std::size_t>(d);
      return *this;
    }
    const_iterator& operator-=(difference_type d) {
      i_ -= static_cast<std::size_t>(d);
      return *this;
    }
    friend const_iterator operator+(const_iterator a, difference_type d) { return a += d; }
    friend const_iterator operator+(difference_type d, const_iterator a) { return a += d; }
    friend const_iterator operator-(const_iterator a, difference_type d) { return a -= d; }
    friend difference_type operator-(const const_iterator& a, const const_iterator& b) {
      return static_cast<difference_type>(a.i_) - static_cast<difference_type>(b.i_);
    }
    friend bool operator==(const const_iterator& a, const const_iterator& b) {
      return a.i_ == b.i_;
    }
    friend bool operator!=(const const_iterator& a, const const_iterator& b) {
      return a.i_ != b.i_;
    }
    friend bool operator<(const const_iterator& a, const const_iterator& b) { return a.i_ < b.i_; }

   private:
    const StateRows* rows_ = nullptr;
    std::size_t i_ = 0;
  };

  // Width -1: fixed by the first push_back.
  StateRows() = default;
  explicit StateRows(Eigen::Index width) : width_(width) {}
  StateRows(std::initializer_list<Eigen::VectorXd> rows) {
    for (const auto& r : rows) push_back(r);
  }

  // Fixes the width (only while empty, or to the width it already has).
  void set_width(Eigen::Index width) {
    SOFTIK_CHECK(rows_ == 0 || width == width_, "a row width of " << width_ << ", got " << width);
    width_ = width;
  }
  Eigen::Index width() const { return width_ < 0 ? 0 : width_; }

  void reserve(std::size_t rows) {
    if (width_ > 0) data_.reserve(rows * static_cast<std::size_t>(width_));
  }

  void push_back(const Eigen::Ref<const Eigen::VectorXd>& row) {
    if (width_ < 0) width_ = row.size();
    if (row.size() != width_) throw_width(row.size());
    const std::size_t w = static_cast<std::size_t>(width_);
    const double* src = row.data();
    if (data_.capacity() - data_.size() < w) {  // beyond the reserved rows
      grow_and_push(src);
      return;
    }
    data_.insert(data_.end(), src, src + w);
    ++rows_;
  }

  void clear() {
    data_.clear();
    rows_ = 0;
  }

  std::size_t size() const { return rows_; }
  bool empty() const { return rows_ == 0; }

  Row operator[](std::size_t i) const {
    return Row(data_.data() + i * static_cast<std::size_t>(width()), width());
  }
  Row front() const { return (*this)[0]; }
  Row back() const { return (*this)[rows_ - 1]; }

  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, rows_}; }

  // Row-major storage, size() * width() values.
  const double* data() const { return data_.data(); }

 private:
  [[noreturn, gnu::noinline, gnu::cold]] void throw_width(Eigen::Index got) const {
    SOFTIK_CHECK_SIZE(got, width_);
    throw std::logic_error("unreachable");
  }
  // Grows geometrically; src may be one of our rows (the buffer moves), so it is copied first.
  [[gnu::noinline]] void grow_and_push(const double* src) {
    const std::size_t w = static_cast<std::size_t>(width_);
    const std::vector<double> row(src, src + w);
    data_.reserve(std::max(2 * data_.capacity(), data_.size() + w));
    data_.insert(data_.end(), row.begin(), row.end());
    ++rows_;
  }

  Eigen::Index width_ = -1;
  std::size_t rows_ = 0;
  std::vector<double> data_;  // rows_ * width values, row after row
};

}  // namespace softik::core
