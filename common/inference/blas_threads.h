#pragma once
// One BLAS thread per process, without torch (the actors' Eigen GEMMs call
// BLAS; models::use_single_thread does this and torch's threads).

namespace irvic::inference {

// Debian's BLAS is OpenBLAS, whose own thread pool would spin on the core the
// other processes need (measured 16.7k vs 23.4k env steps/s end to end).
void use_single_blas_thread();

}  // namespace irvic::inference
