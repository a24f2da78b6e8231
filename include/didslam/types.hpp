// Fixed-size Eigen aliases shared by the core (STYLE 6: no unbounded types).
#pragma once

#include <Eigen/Core>

namespace didslam {

template <typename S> using Vec2 = Eigen::Matrix<S, 2, 1>;
template <typename S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S> using Vec4 = Eigen::Matrix<S, 4, 1>;
template <typename S> using Vec6 = Eigen::Matrix<S, 6, 1>;
template <typename S> using Mat2 = Eigen::Matrix<S, 2, 2>;
template <typename S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <typename S> using Mat4 = Eigen::Matrix<S, 4, 4>;
template <typename S> using Mat6 = Eigen::Matrix<S, 6, 6>;
template <typename S, int R, int C> using Mat = Eigen::Matrix<S, R, C>;

/// Quaternion as a 4-vector (w, x, y, z), Hamilton — the layout of q_WC in x.
template <typename S> using Quat = Vec4<S>;

/// A column-major view of a dense matrix over caller storage: element (r, c)
/// at data[r + c * stride]. Views never own and never allocate; the large
/// matrices (P, S, gains) are views over storage inside their owner.
template <typename S>
struct MatrixView {
  S* data = nullptr;
  int rows = 0;
  int cols = 0;
  int stride = 0;
  S& operator()(int r, int c) const { return data[r + c * stride]; }
};

template <typename S>
struct ConstMatrixView {
  const S* data = nullptr;
  int rows = 0;
  int cols = 0;
  int stride = 0;
  ConstMatrixView() = default;
  ConstMatrixView(const S* d, int r, int c, int s) : data(d), rows(r), cols(c), stride(s) {}
  ConstMatrixView(const MatrixView<S>& v)  // NOLINT: a mutable view is readable
      : data(v.data), rows(v.rows), cols(v.cols), stride(v.stride) {}
  const S& operator()(int r, int c) const { return data[r + c * stride]; }
};

/// Offset of column c in a symmetric matrix stored as its lower triangle,
/// packed by columns within a fixed capacity: column c holds rows c ..
/// capacity - 1 contiguously, and element (r, c), r >= c, is at
/// data[packedColumnBase(c, capacity) + r]. The whole triangle takes
/// capacity (capacity + 1) / 2 scalars, and a matrix growing or shrinking
/// inside the capacity keeps every column where it is.
constexpr int packedColumnBase(int c, int capacity) { return c * capacity - c * (c + 1) / 2; }

/// A read-only view of such a packed symmetric matrix, rows x rows: (r, c)
/// and (c, r) are the same stored element.
template <typename S>
struct ConstSymmetricView {
  const S* data = nullptr;
  int rows = 0;
  int cols = 0;
  int capacity = 0;
  ConstSymmetricView() = default;
  ConstSymmetricView(const S* d, int n, int cap) : data(d), rows(n), cols(n), capacity(cap) {}
  const S& operator()(int r, int c) const {
    return r >= c ? data[packedColumnBase(c, capacity) + r] : data[packedColumnBase(r, capacity) + c];
  }
};

}  // namespace didslam
