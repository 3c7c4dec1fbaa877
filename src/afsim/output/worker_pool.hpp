#pragma once
// The one worker pool of the library: a command's independent runs on threads, each thread
// taking the next one when it is free (the rate study's and the comparison's runs,
// study/rate_study.hpp; a sweep's cases, sweep/sweep_runner.hpp; the fit's Jacobian columns,
// calibration/fit.cpp). Here, below all three (study, sweep and calibration stand on output/).
//
// Which thread runs what is not fixed: a result must depend on its index (its random stream,
// its parameters) alone, so that the same seed gives the same numbers whatever the thread count.
#include <cstddef>
#include <functional>

namespace afsim {

/// Runs `worker` on `threads` threads (at least one), the calling thread one of them, and returns
/// when every copy has returned. `worker` takes its own work (e.g. from a shared counter).
void run_on_threads(int threads, const std::function<void()>& worker);

/// Calls work(i) once for every i in [0, n), on up to `threads` threads (at least one, at most
/// n, the calling thread one of them), each taking the next i when it is free; returns when all
/// are done. work must not throw: a caller keeps its errors per index (and skips the rest, if it
/// stops at the first, by returning at once).
void for_each_index(std::size_t n, int threads, const std::function<void(std::size_t)>& work);

}  // namespace afsim
