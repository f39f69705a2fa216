// Prints a problem's residual, Jacobian values (cj = 250) and observables at the state read
// from STATE (three lines of hexadecimal floats: t; y; y'), as hexadecimal floats (exact):
// the C++ side of tests/python/test_problem.py's bit-for-bit comparison.
// Usage: problem_values NAME STATE
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "railquake/problem/problem.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: problem_values NAME STATE\n");
    return 2;
  }
  try {
    railquake::Problem p = railquake::Problem::open(argv[1]);
    const auto n = static_cast<std::size_t>(p.size());
    std::ifstream in(argv[2]);
    auto read_line = [&in] {
      std::string line, word;
      std::getline(in, line);
      std::istringstream s(line);
      std::vector<double> v;
      while (s >> word) v.push_back(std::strtod(word.c_str(), nullptr));  // strtod reads hex floats
      return v;
    };
    const std::vector<double> tv = read_line(), y = read_line(), yp = read_line();
    if (tv.size() != 1 || y.size() != n || yp.size() != n) {
      std::fprintf(stderr, "problem_values: %s: expected t, then %zu values of y and of y'\n", argv[2], n);
      return 2;
    }
    const double t = tv[0];
    std::vector<double> F(n);
    p.residual(t, y, yp, F);
    std::vector<double> J(static_cast<std::size_t>(p.nnz()));
    p.jacobian(t, y, yp, 250.0, J);
    std::vector<double> o(p.observable_names().size());
    p.observe(t, y, yp, o);
    auto put = [](const char* what, const std::vector<double>& v) {
      std::printf("%s", what);
      for (double x : v) std::printf(" %a", x);
      std::printf("\n");
    };
    put("residual", F);
    put("jacobian", J);
    put("observables", o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "problem_values: %s\n", e.what());
    return 1;
  }
  return 0;
}
