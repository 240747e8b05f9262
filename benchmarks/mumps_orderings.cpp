// Factorisation cost of one KKT matrix under MUMPS's orderings, with the
// controls Ipopt used. The matrix comes from libocelot_mumps_counter.so:
//
//   OCELOT_MUMPS_DUMP=kkt.mtx OCELOT_MUMPS_DUMP_AT=350
//     LD_PRELOAD=build/lib/libocelot_mumps_counter.so build/bin/ocelot run CONFIG --output DIR
//   (one command line)
//   build/bin/bench_mumps_orderings kkt.mtx --orderings 3,0,2,4,6 --analyses 3
//
// For each ordering (MUMPS's ICNTL(7): 0 AMD, 2 AMF, 3 SCOTCH, 4 PORD, 5 METIS,
// 6 QAMD, 7 automatic) it analyses the matrix `analyses` times in a row, as
// Ipopt does at each solve (SCOTCH's result changes from one to the next), and
// factorises it `factorisations` times after each analysis. It prints the
// median times, MUMPS's predicted flops, the factor entries and the negative
// pivots (the inertia Ipopt checks), and each median against the first row's.
// A whole walking run is not needed to compare orderings, and one matrix
// compares them on the same numbers.
#include <dmumps_c.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Kkt {
  int n = 0;
  std::vector<int> irn, jcn;
  std::vector<double> values;
  std::vector<int> icntl;    // 60, as Ipopt set them
  std::vector<double> cntl;  // 15
};

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "bench_mumps_orderings: " << message << "\n";
  std::exit(2);
}

// Reads the counter's Matrix Market file; errors name the file and line.
Kkt readKkt(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail("cannot open " + path);
  Kkt kkt;
  std::string line;
  int line_no = 0;
  const auto where = [&] { return path + ":" + std::to_string(line_no); };
  if (!std::getline(in, line) || line.rfind("%%MatrixMarket matrix coordinate real symmetric", 0))
    fail(path + ":1: not a Matrix Market coordinate real symmetric file");
  ++line_no;
  int rows = 0, cols = 0, entries = -1;
  while (entries < 0 && std::getline(in, line)) {
    ++line_no;
    std::istringstream fields(line);
    std::string head;
    fields >> head;
    if (head == "%") {
      std::string name;
      fields >> name;
      if (name == "icntl")
        for (int v; fields >> v;) kkt.icntl.push_back(v);
      else if (name == "cntl")
        for (double v; fields >> v;) kkt.cntl.push_back(v);
    } else if (!head.empty() && head[0] != '%') {
      std::istringstream sizes(line);
      if (!(sizes >> rows >> cols >> entries) || rows != cols || rows <= 0 || entries <= 0)
        fail(where() + ": expected 'n n entries' of a square matrix");
    }
  }
  if (entries < 0) fail(path + ": no size line");
  if (kkt.icntl.size() != 60 || kkt.cntl.size() != 15)
    fail(path +
         ": the '% icntl' (60 values) and '% cntl' (15 values) lines are missing; write "
         "the file with libocelot_mumps_counter.so");
  kkt.n = rows;
  kkt.irn.reserve(entries);
  kkt.jcn.reserve(entries);
  kkt.values.reserve(entries);
  while (static_cast<int>(kkt.irn.size()) < entries && std::getline(in, line)) {
    ++line_no;
    std::istringstream fields(line);
    int i = 0, j = 0;
    double v = 0.0;
    if (!(fields >> i >> j >> v) || i < 1 || j < 1 || i > rows || j > rows)
      fail(where() +
           ": expected 'row column value' with 1 <= row, column <= " + std::to_string(rows));
    kkt.irn.push_back(i);
    kkt.jcn.push_back(j);
    kkt.values.push_back(v);
  }
  if (static_cast<int>(kkt.irn.size()) != entries)
    fail(path + ": " + std::to_string(kkt.irn.size()) + " entries, the size line says " +
         std::to_string(entries));
  return kkt;
}

std::vector<int> parseList(const std::string& text, const std::string& option) {
  std::vector<int> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end || v < 0 || v > 7 || v == 1)
      fail(option + ": '" + item + "' is not a MUMPS ordering (0, 2-7)");
    out.push_back(static_cast<int>(v));
  }
  if (out.empty()) fail(option + ": no ordering given");
  return out;
}

int parseCount(const char* text, const std::string& option) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (!*text || *end || v < 1 || v > 1000) fail(option + ": expected a count in 1..1000");
  return static_cast<int>(v);
}

const char* orderingName(int ordering) {
  switch (ordering) {
    case 0:
      return "AMD";
    case 2:
      return "AMF";
    case 3:
      return "SCOTCH";
    case 4:
      return "PORD";
    case 5:
      return "METIS";
    case 6:
      return "QAMD";
    case 7:
      return "automatic";
    default:
      return "?";
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double secondsOf(DMUMPS_STRUC_C& id) {
  const auto t0 = std::chrono::steady_clock::now();
  dmumps_c(&id);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cout << "usage: bench_mumps_orderings FILE.mtx [--orderings 3,0,2,4,6] [--analyses N] "
                 "[--factorisations N]\n(FILE from libocelot_mumps_counter.so with "
                 "OCELOT_MUMPS_DUMP; see the top of benchmarks/mumps_orderings.cpp)\n";
    return argc < 2 ? 2 : 0;
  }
  const Kkt kkt = readKkt(argv[1]);
  std::vector<int> orderings = {kkt.icntl[6]};
  int analyses = 1, factorisations = 15;
  for (int a = 2; a < argc; ++a) {
    const std::string option = argv[a];
    if (a + 1 >= argc) fail(option + ": missing value");
    if (option == "--orderings")
      orderings = parseList(argv[++a], option);
    else if (option == "--analyses")
      analyses = parseCount(argv[++a], option);
    else if (option == "--factorisations")
      factorisations = parseCount(argv[++a], option);
    else
      fail("unknown option " + option);
  }
  // As the ipopt plugin does by default: one SCOTCH thread, a reproducible ordering.
  setenv("SCOTCH_PTHREAD_NUMBER", "1", 0);

  DMUMPS_STRUC_C id{};
  id.job = -1;
  id.par = 1;
  id.sym = 2;                 // general symmetric, as Ipopt
  id.comm_fortran = -987654;  // MUMPS's USE_COMM_WORLD
  dmumps_c(&id);
  std::vector<int> irn = kkt.irn, jcn = kkt.jcn;
  std::vector<double> values(kkt.values.size());
  id.n = kkt.n;
  id.nz = static_cast<int>(kkt.irn.size());
  id.irn = irn.data();
  id.jcn = jcn.data();
  id.a = values.data();

  std::printf("%s: n = %d, %d entries; Ipopt's ICNTL(6) %d, ICNTL(8) %d, pivot tolerance %g\n",
              argv[1], kkt.n, id.nz, kkt.icntl[5], kkt.icntl[7], kkt.cntl[0]);
  std::printf("%-16s %3s %12s %14s %16s %10s %9s %8s\n", "ordering", "#", "analysis ms",
              "predicted flop", "factorisation ms", "entries", "negative", "ratio");
  double first_median = 0.0;
  for (int ordering : orderings) {
    for (int a = 0; a < analyses; ++a) {
      std::copy(kkt.icntl.begin(), kkt.icntl.end(), id.icntl);
      std::copy(kkt.cntl.begin(), kkt.cntl.end(), id.cntl);
      id.icntl[0] = id.icntl[1] = id.icntl[2] = id.icntl[3] = 0;  // quiet
      id.icntl[6] = ordering;
      std::copy(kkt.values.begin(), kkt.values.end(), values.begin());
      id.job = 1;
      const double analysis_s = secondsOf(id);
      if (id.infog[0] < 0) {
        std::printf("%-16s %3d analysis failed: INFOG(1) = %d, INFOG(2) = %d\n",
                    orderingName(ordering), a, id.infog[0], id.infog[1]);
        break;
      }
      const int used = id.infog[6];  // the ordering MUMPS actually used
      const double flops = id.rinfog[0];
      std::vector<double> times;
      for (int f = 0; f < factorisations; ++f) {
        std::copy(kkt.values.begin(), kkt.values.end(), values.begin());
        id.job = 2;
        times.push_back(secondsOf(id));
        if (id.infog[0] < 0) {
          std::printf("%-16s %3d factorisation failed: INFOG(1) = %d\n", orderingName(ordering), a,
                      id.infog[0]);
          return 1;
        }
      }
      const double m = median(times);
      if (first_median == 0.0) first_median = m;
      const long entries = id.infog[28] >= 0 ? id.infog[28] : -1000000L * id.infog[28];
      std::printf("%-16s %3d %12.1f %14.4g %16.2f %10ld %9d %8.2f\n",
                  used == ordering
                      ? orderingName(ordering)
                      : (std::string(orderingName(ordering)) + "->" + orderingName(used)).c_str(),
                  a, 1e3 * analysis_s, flops, 1e3 * m, entries, id.infog[11], m / first_median);
    }
  }
  id.job = -2;
  dmumps_c(&id);
  return 0;
}
