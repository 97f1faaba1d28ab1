// Synthesis benchmark: for each instance, in a child process (so peak RSS is
// the instance's own), load the components, compose the plant alone (for the
// plant size that libFAUDES reports), then synthesize the supremal
// controllable nonblocking supervisor for K = plant || specs. Prints one row
// per instance next to libFAUDES' measured figures, optionally into SQLite.
//
//   shoal_des_bench                          # all Ciolek instances + families
//   shoal_des_bench --filter TL --timeout 120
//   shoal_des_bench --family philosophers:10 --family serialline:9:1
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "des/families.h"
#include "common/input_error.h"
#include "des/model_io.h"
#include "des/product.h"
#include "des/synthesis.h"

namespace fs = std::filesystem;
using namespace shoal::des;

namespace {

struct Instance {
  std::string label;      // as in the libFAUDES CSV: ciolek_TL_n4_k3, own_philosophers_N10, ...
  std::string source;     // a Supremica file, a files.txt folder, or a family spec
  enum Kind { Supremica, GenFolder, Generated } kind;
};

struct Measured {  // what a child reports
  std::uint64_t plant_states = 0, plant_trans = 0, k_states = 0, k_trans = 0, sup_states = 0, sup_trans = 0;
  double load_s = 0, compose_s = 0, synth_s = 0, wall_s = 0;
  long maxrss_kb = 0;
  std::string status = "ok";
};

struct Reference {  // libFAUDES 2.34g, from the CSV in shared/
  int rc = -1;
  double supcon_s = 0, wall_s = 0;
  long maxrss_kb = 0;
  std::uint64_t sup_states = 0, sup_trans = 0;
  bool has_sup = false;
};

std::map<std::string, Reference> read_reference(const std::string& path) {
  std::map<std::string, Reference> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    while (f.size() < 13) f.emplace_back();
    Reference r;
    r.rc = f[1].empty() ? -1 : std::stoi(f[1]);
    if (!f[10].empty()) r.supcon_s = std::stod(f[10]);
    if (!f[8].empty()) {
      r.sup_states = std::stoull(f[8]);
      r.sup_trans = std::stoull(f[9]);
      r.has_sup = true;
    }
    if (!f[11].empty()) r.maxrss_kb = std::stol(f[11]);
    if (!f[12].empty()) r.wall_s = std::stod(f[12]);
    out[f[0]] = r;
  }
  return out;
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs in the child. Everything it needs is loaded here, after the fork.
Measured run_instance(const Instance& inst) {
  Measured m;
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<Automaton> plants, specs;
  auto t0 = std::chrono::steady_clock::now();
  if (inst.kind == Instance::Supremica) {
    for (auto& t : read_models(inst.source)) (t.role == Role::Plant ? plants : specs).push_back(std::move(t.automaton));
  } else if (inst.kind == Instance::GenFolder) {
    std::ifstream in(inst.source + "/files.txt");
    bool spec = false;
    for (std::string w; in >> w;) {
      if (w == "-p") spec = false;
      else if (w == "-s") spec = true;
      else (spec ? specs : plants).push_back(read_automaton(inst.source + "/" + w));
    }
  } else {
    auto f = family_by_name(inst.source);
    if (!f) throw shoal::InputError("", 0, "unknown family " + inst.source);
    plants = std::move(f->plants);
    specs = std::move(f->specs);
  }
  m.load_s = since(t0);
  std::vector<const Automaton*> p, s;
  for (const auto& a : plants) p.push_back(&a);
  for (const auto& a : specs) s.push_back(&a);

  t0 = std::chrono::steady_clock::now();
  {
    const ProductGraph g = explore_product({p, {}});
    m.plant_states = g.num_states();
    m.plant_trans = g.num_transitions();
  }  // freed before synthesis: peak memory is the larger of the two phases
  m.compose_s = since(t0);

  t0 = std::chrono::steady_clock::now();
  const SynthesisResult r = synthesize({p, s});
  m.synth_s = since(t0);
  m.k_states = r.stats.product_states;
  m.k_trans = r.stats.product_transitions;
  m.sup_states = r.stats.supervisor_states;
  m.sup_trans = r.stats.supervisor_transitions;
  m.wall_s = since(t_start);
  return m;
}

Measured run_in_child(const Instance& inst, int timeout_s, long mem_limit_mb) {
  int fd[2];
  if (pipe(fd) != 0) return Measured{.status = "pipe failed"};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    alarm(static_cast<unsigned>(timeout_s));
    rlimit lim{static_cast<rlim_t>(mem_limit_mb) << 20, static_cast<rlim_t>(mem_limit_mb) << 20};
    setrlimit(RLIMIT_AS, &lim);
    std::string line;
    try {
      const Measured m = run_instance(inst);
      line = fmt::format("ok {} {} {} {} {} {} {} {} {} {}\n", m.plant_states, m.plant_trans, m.k_states, m.k_trans,
                         m.sup_states, m.sup_trans, m.load_s, m.compose_s, m.synth_s, m.wall_s);
    } catch (const std::bad_alloc&) {
      line = "oom\n";
    } catch (const std::exception& e) {
      line = fmt::format("error {}\n", e.what());
    }
    if (write(fd[1], line.data(), line.size()) < 0) _exit(3);
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[512];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  Measured m;
  m.maxrss_kb = ru.ru_maxrss;
  if (WIFSIGNALED(status)) {
    m.status = WTERMSIG(status) == SIGALRM ? fmt::format("timeout>{}s", timeout_s) : "killed";
    return m;
  }
  std::istringstream in(text);
  std::string tag;
  in >> tag;
  if (tag != "ok") {
    m.status = tag.empty() ? "crashed" : text.substr(0, text.size() - 1);
    return m;
  }
  in >> m.plant_states >> m.plant_trans >> m.k_states >> m.k_trans >> m.sup_states >> m.sup_trans >> m.load_s >>
      m.compose_s >> m.synth_s >> m.wall_s;
  return m;
}

std::vector<Instance> ciolek_instances(const std::string& dir) {
  std::vector<Instance> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& fam : {"TL", "DP", "CM", "BW", "AT", "TA"}) {
    for (int n = 1; n <= 6; ++n) {
      for (int k = 1; k <= 6; ++k) {
        const std::string file = fmt::format("{}/{}/{}-{}-{}.xml", dir, fam, fam, n, k);
        if (fs::exists(file)) out.push_back({fmt::format("ciolek_{}_n{}_k{}", fam, n, k), file, Instance::Supremica});
      }
    }
  }
  return out;
}

std::vector<Instance> default_families() {
  std::vector<Instance> out;
  for (int n : {6, 8, 10, 11, 12}) out.push_back({fmt::format("own_philosophers_N{}", n), fmt::format("philosophers:{}", n), Instance::Generated});
  for (int n : {4, 6, 8, 9, 10, 11}) out.push_back({fmt::format("own_serialline_N{}_K1", n), fmt::format("serialline:{}:1", n), Instance::Generated});
  for (int n : {4, 5, 6, 7, 8}) out.push_back({fmt::format("own_serialline_N{}_K3", n), fmt::format("serialline:{}:3", n), Instance::Generated});
  for (int n : {3, 4, 5, 6, 7}) out.push_back({fmt::format("own_serialline_bd_N{}_K2", n), fmt::format("serialline_bd:{}:2", n), Instance::Generated});
  for (auto [n, k] : std::vector<std::pair<int, int>>{{1, 1}, {2, 1}, {3, 1}, {4, 1}, {5, 1}, {6, 1}, {8, 1}, {10, 1}, {1, 2}, {2, 2}, {3, 2}, {4, 2}, {5, 2}, {1, 3}, {2, 3}, {3, 3}}) {
    out.push_back({fmt::format("own_cmt_n{}_k{}", n, k), fmt::format("cmt:{}:{}", n, k), Instance::Generated});
  }
  // Seeded random problems: 6 components of 6 states over 16 shared events, 2 specs.
  for (int s : {1, 2, 3}) {
    out.push_back({fmt::format("random_seed{}", s), fmt::format("random:{}:6:6:16:2:4", s), Instance::Generated});
  }
  return out;
}

void store(sqlite3* db, const Instance& i, const Measured& m, const Reference* ref) {
  if (!db) return;
  const std::string sql = fmt::format(
      "INSERT INTO runs VALUES('{}','{}',{},{},{},{},{},{},{},{},{},{},{},'{}',{},{})", i.label, i.source, m.plant_states,
      m.plant_trans, m.k_states, m.k_trans, m.sup_states, m.sup_trans, m.load_s, m.compose_s, m.synth_s, m.wall_s,
      m.maxrss_kb, m.status, ref ? ref->supcon_s : -1, ref ? ref->wall_s : -1);
  sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shoal synthesis benchmark (supremal controllable nonblocking supervisor)"};
  std::string shared = SHOAL_SHARED_DIR;
  std::string filter, db_path;
  std::vector<std::string> families;
  int timeout_s = 60;
  long mem_mb = 20000;
  bool no_ciolek = false, no_families = false;
  app.add_option("--shared", shared, "the shared/ folder with reference/des/bench");
  app.add_option("--filter", filter, "run only instances whose label contains this");
  app.add_option("--family", families, "run this generated family instead of the defaults (e.g. philosophers:10)");
  app.add_option("--timeout", timeout_s, "seconds per instance");
  app.add_option("--mem-limit-mb", mem_mb, "address-space limit per instance");
  app.add_flag("--no-ciolek", no_ciolek, "skip the Ciolek instances");
  app.add_flag("--no-families", no_families, "skip the generated families");
  app.add_option("--db", db_path, "also store the rows in this SQLite file (table runs)");
  CLI11_PARSE(app, argc, argv);

  const std::string bench = shared + "/reference/des/bench";
  const auto reference = read_reference(bench + "/libfaudes-supcon-measured.csv");
  std::vector<Instance> todo;
  for (const char* c : {"sf", "tl", "agv", "ph5", "cmt_1_1", "cmtf_1_1"}) {
    todo.push_back({fmt::format("classic_{}", c), bench + "/classic/" + c, Instance::GenFolder});
  }
  if (!no_ciolek) {
    auto c = ciolek_instances(bench + "/ciolek");
    todo.insert(todo.end(), c.begin(), c.end());
  }
  if (!families.empty()) {
    for (const auto& f : families) todo.push_back({f, f, Instance::Generated});
  } else if (!no_families) {
    auto f = default_families();
    todo.insert(todo.end(), f.begin(), f.end());
  }

  sqlite3* db = nullptr;
  if (!db_path.empty()) {
    if (sqlite3_open(db_path.c_str(), &db) != SQLITE_OK) {
      fmt::print(stderr, "cannot open {}\n", db_path);
      return 2;
    }
    sqlite3_exec(db,
                 "CREATE TABLE IF NOT EXISTS runs(label TEXT, source TEXT, plant_states INT, plant_trans INT, "
                 "k_states INT, k_trans INT, sup_states INT, sup_trans INT, load_s REAL, compose_s REAL, "
                 "synth_s REAL, wall_s REAL, maxrss_kb INT, status TEXT, libfaudes_supcon_s REAL, libfaudes_wall_s REAL)",
                 nullptr, nullptr, nullptr);
  }

  fmt::print("{:<28} {:>10} {:>11} {:>10} {:>11} {:>9} {:>10} {:>8} {:>8} {:>8} | {:>9} {:>8} {:>8} {:>7} {:>5}\n",
             "instance", "plant_st", "plant_tr", "K_st", "K_tr", "sup_st", "sup_tr", "synth_s", "wall_s", "peak_MB",
             "lf_supcon", "lf_wall", "lf_MB", "speedup", "same");
  int mismatches = 0;
  for (const auto& inst : todo) {
    if (!filter.empty() && inst.label.find(filter) == std::string::npos) continue;
    const Measured m = run_in_child(inst, timeout_s, mem_mb);
    auto it = reference.find(inst.label);
    const Reference* ref = it == reference.end() ? nullptr : &it->second;
    std::string lf = fmt::format("{:>9} {:>8} {:>8} {:>7} {:>5}", "", "", "", "", "");
    if (ref) {
      const bool lf_done = ref->rc == 0;
      std::string speed = lf_done && m.status == "ok" ? fmt::format("{:.1f}x", ref->supcon_s / std::max(m.synth_s, 1e-6)) : "";
      std::string same = !ref->has_sup || m.status != "ok" ? "" : (ref->sup_states == m.sup_states && ref->sup_trans == m.sup_trans) ? "yes" : "NO";
      if (same == "NO") ++mismatches;
      lf = fmt::format("{:>9} {:>8} {:>8} {:>7} {:>5}", lf_done ? fmt::format("{:.3f}", ref->supcon_s) : ">60s",
                       fmt::format("{:.2f}", ref->wall_s), ref->maxrss_kb / 1024, speed, same);
    }
    if (m.status == "ok") {
      fmt::print("{:<28} {:>10} {:>11} {:>10} {:>11} {:>9} {:>10} {:>8.3f} {:>8.3f} {:>8} | {}\n", inst.label,
                 m.plant_states, m.plant_trans, m.k_states, m.k_trans, m.sup_states, m.sup_trans, m.synth_s, m.wall_s,
                 m.maxrss_kb / 1024, lf);
    } else {
      fmt::print("{:<28} {:>10} {:>8} | {}\n", inst.label, m.status, m.maxrss_kb / 1024, lf);
    }
    std::fflush(stdout);
    store(db, inst, m, ref);
  }
  if (db) sqlite3_close(db);
  fmt::print("supervisor size differences from libFAUDES: {}\n", mismatches);
  return 0;
}
