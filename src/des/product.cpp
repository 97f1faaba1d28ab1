#include "des/product.h"

#include <algorithm>
#include <bit>

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::des {

namespace {

struct GlobalEvents {
  Alphabet alphabet;
  std::vector<std::vector<EventId>> to_global;
};

// Controllability is a property of the plant: the first `num_plants`
// components decide it, and must agree among themselves. A specification's
// own flags are not consulted for plant events (libFAUDES' specifications are
// plain generators without attributes); only specifications sharing an event
// the plant lacks must agree with each other.
GlobalEvents make_global_events(const std::vector<const Automaton*>& comps, std::size_t num_plants) {
  GlobalEvents g;
  std::vector<std::size_t> first_owner;
  for (std::size_t ci = 0; ci < comps.size(); ++ci) {
    const Automaton* a = comps[ci];
    std::vector<EventId> map(a->num_events());
    for (EventId e = 0; e < a->num_events(); ++e) {
      const std::string& name = a->events().name(e);
      auto found = g.alphabet.find(name);
      if (!found) {
        map[e] = g.alphabet.add(name, a->events().controllable(e));
        first_owner.push_back(ci);
        continue;
      }
      const bool plant_decided = first_owner[*found] < num_plants && ci >= num_plants;
      if (!plant_decided && g.alphabet.controllable(*found) != a->events().controllable(e)) {
        const Automaton* other = comps[first_owner[*found]];
        throw InputError(a->source(), 0,
                         fmt::format("event '{}' is {} here but {} in '{}' ({})", name,
                                     a->events().controllable(e) ? "controllable" : "uncontrollable",
                                     g.alphabet.controllable(*found) ? "controllable" : "uncontrollable",
                                     other->name(), other->source()));
      }
      map[e] = *found;
    }
    g.to_global.push_back(std::move(map));
  }
  return g;
}

std::vector<const Automaton*> all_components(const ProductInput& in) {
  std::vector<const Automaton*> comps(in.plants);
  comps.insert(comps.end(), in.specs.begin(), in.specs.end());
  return comps;
}

inline std::uint64_t mix(std::uint64_t x) {  // splitmix64 finalizer
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

// Interns packed tuples. Slots hold (tag, id): for one-word tuples the tag is
// the tuple itself, so a lookup touches one cache line and never `keys`; for
// wider tuples the tag is the 64-bit hash and `keys` is read only on a tag
// match. Callers hash and prefetch a whole batch of successors before
// interning them, which hides most of the memory latency of big tables.
class TupleTable {
 public:
  TupleTable(std::vector<std::uint64_t>& keys, std::uint32_t words) : keys_(keys), words_(words) {
    slots_.assign(1u << 12, Slot{0, kEmpty});
  }

  std::uint64_t hash(const std::uint64_t* key) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (std::uint32_t w = 0; w < words_; ++w) h = mix(h ^ key[w]) + w;
    return h;
  }
  // Makes room for `extra` insertions without a rehash in between.
  void reserve_for(std::size_t extra) {
    while ((count_ + extra) * 20 > slots_.size() * 13) grow();  // load <= 0.65
  }
  void prefetch(std::uint64_t h) const { __builtin_prefetch(&slots_[h & (slots_.size() - 1)]); }

  // The id of `key` (hash `h`), appending it to `keys` as a new state if unseen.
  std::pair<StateId, bool> intern(const std::uint64_t* key, std::uint64_t h) {
    const std::uint64_t mask = slots_.size() - 1;
    const std::uint64_t tag = words_ == 1 ? key[0] : h;
    for (std::uint64_t i = h & mask;; i = (i + 1) & mask) {
      Slot& slot = slots_[i];
      if (slot.id == kEmpty) {
        slot = Slot{tag, static_cast<StateId>(count_++)};
        keys_.insert(keys_.end(), key, key + words_);
        return {slot.id, true};
      }
      if (slot.tag == tag && (words_ == 1 || same_key(key, slot.id))) return {slot.id, false};
    }
  }
  std::size_t memory_bytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  static constexpr StateId kEmpty = UINT32_MAX;
  struct Slot {
    std::uint64_t tag;
    StateId id;
  };
  bool same_key(const std::uint64_t* key, StateId id) const {
    const std::uint64_t* other = keys_.data() + std::size_t(id) * words_;
    for (std::uint32_t w = 0; w < words_; ++w) {
      if (key[w] != other[w]) return false;
    }
    return true;
  }
  void grow() {
    std::vector<Slot> next(slots_.size() * 2, Slot{0, kEmpty});
    const std::uint64_t mask = next.size() - 1;
    for (const Slot& slot : slots_) {
      if (slot.id == kEmpty) continue;
      const std::uint64_t h = words_ == 1 ? hash(&slot.tag) : slot.tag;
      std::uint64_t i = h & mask;
      while (next[i].id != kEmpty) i = (i + 1) & mask;
      next[i] = slot;
    }
    slots_.swap(next);
  }

  std::vector<std::uint64_t>& keys_;
  std::uint32_t words_;
  std::vector<Slot> slots_;
  std::size_t count_ = 0;
};

}  // namespace

void validate_product_input(const ProductInput& in, bool require_spec_in_plant) {
  const auto comps = all_components(in);
  GlobalEvents g = make_global_events(comps, in.plants.size());  // throws on controllability mismatch
  if (!require_spec_in_plant || in.plants.empty()) return;
  Alphabet plant_events = make_global_events(in.plants, in.plants.size()).alphabet;
  for (const Automaton* s : in.specs) {
    for (EventId e = 0; e < s->num_events(); ++e) {
      if (!plant_events.find(s->events().name(e))) {
        throw InputError(s->source(), 0,
                         fmt::format("specification '{}' uses event '{}', which is not in the plant's alphabet",
                                     s->name(), s->events().name(e)));
      }
    }
  }
}

EventId ProductGraph::blocked_event(StateId s) const {
  auto it = std::lower_bound(bad_states.begin(), bad_states.end(), std::pair<StateId, EventId>{s, 0});
  return (it != bad_states.end() && it->first == s) ? it->second : kNoEvent;
}

std::size_t ProductGraph::memory_bytes() const {
  return begin.capacity() * 8 + events.capacity() * 4 + targets.capacity() * 4 + flags.capacity() +
         keys.capacity() * 8 + bad_states.capacity() * 8;
}

ProductGraph explore_product(const ProductInput& in, const ExploreOptions& options) {
  ProductGraph g;
  g.components = all_components(in);
  g.num_plants_ = in.plants.size();
  GlobalEvents ge = make_global_events(g.components, in.plants.size());
  g.alphabet = std::move(ge.alphabet);
  g.to_global = std::move(ge.to_global);
  const std::size_t C = g.components.size();
  const std::size_t E = g.alphabet.size();
  const std::size_t P = in.plants.size();

  for (const Automaton* a : g.components) {
    if (a->empty()) return g;  // one empty component: the product is empty
  }

  // Bit fields, packed greedily so that no field straddles two words.
  std::uint32_t word = 0, used = 0;
  for (const Automaton* a : g.components) {
    std::uint32_t bits = std::max<std::uint32_t>(1, std::bit_width(a->num_states() - 1));
    if (used + bits > 64) {
      ++word;
      used = 0;
    }
    g.fields.push_back({word, used, bits == 64 ? ~0ULL : ((1ULL << bits) - 1)});
    used += bits;
  }
  g.words = word + 1;
  const std::uint32_t W = g.words;

  // Per event: which components take part, split into plants and specs.
  std::vector<std::vector<std::uint32_t>> participants(E);
  std::vector<std::uint32_t> n_plant(E, 0), n_spec(E, 0);
  for (std::size_t c = 0; c < C; ++c) {
    for (EventId ge_id : g.to_global[c]) {
      participants[ge_id].push_back(static_cast<std::uint32_t>(c));
      (c < P ? n_plant : n_spec)[ge_id]++;
    }
  }
  std::vector<std::uint8_t> controllable(E);
  for (EventId e = 0; e < E; ++e) controllable[e] = g.alphabet.controllable(e);

  TupleTable table(g.keys, W);
  std::vector<std::uint64_t> cur(W);
  for (std::size_t c = 0; c < C; ++c) {
    const auto& f = g.fields[c];
    cur[f.word] |= std::uint64_t(g.components[c]->initial()) << f.shift;
  }
  table.reserve_for(1);
  table.intern(cur.data(), table.hash(cur.data()));

  std::vector<std::uint32_t> cnt_plant(E, 0), cnt_spec(E, 0);
  std::vector<StateId> local_target(C * E);
  std::vector<EventId> touched, succ_events;
  std::vector<std::uint64_t> succ_keys, succ_hashes;  // one state's successors, batched
  std::vector<StateId> local(C);

  for (std::size_t s = 0; s < g.keys.size() / W; ++s) {
    std::copy_n(g.keys.data() + s * W, W, cur.data());
    bool marked = true;
    touched.clear();
    for (std::size_t c = 0; c < C; ++c) {
      const auto& f = g.fields[c];
      const StateId q = static_cast<StateId>((cur[f.word] >> f.shift) & f.mask);
      local[c] = q;
      const Automaton& a = *g.components[c];
      marked = marked && a.marked(q);
      auto evs = a.out_events(q);
      auto tgs = a.out_targets(q);
      const auto& map = g.to_global[c];
      auto& cnt = c < P ? cnt_plant : cnt_spec;
      for (std::size_t i = 0; i < evs.size(); ++i) {
        const EventId e = map[evs[i]];
        if (cnt_plant[e] == 0 && cnt_spec[e] == 0) touched.push_back(e);
        ++cnt[e];
        local_target[c * E + e] = tgs[i];
      }
    }
    std::sort(touched.begin(), touched.end());
    std::uint8_t flag = marked ? ProductGraph::kMarked : 0;
    succ_keys.clear();
    succ_events.clear();
    for (EventId e : touched) {
      const bool plant_ok = cnt_plant[e] == n_plant[e] && (!options.shared_events_only || participants[e].size() == C);
      const bool spec_ok = cnt_spec[e] == n_spec[e];
      cnt_plant[e] = cnt_spec[e] = 0;
      if (plant_ok && spec_ok) {
        const std::size_t at = succ_keys.size();
        succ_keys.insert(succ_keys.end(), cur.begin(), cur.end());
        std::uint64_t* next = succ_keys.data() + at;
        for (std::uint32_t c : participants[e]) {
          const auto& f = g.fields[c];
          next[f.word] = (next[f.word] & ~(f.mask << f.shift)) |
                         (std::uint64_t(local_target[c * E + e]) << f.shift);
        }
        succ_events.push_back(e);
      } else if (plant_ok && !controllable[e] && !(flag & ProductGraph::kBad)) {
        flag |= ProductGraph::kBad;
        g.bad_states.emplace_back(static_cast<StateId>(s), e);
      }
    }
    const std::size_t n_succ = succ_events.size();
    table.reserve_for(n_succ);
    succ_hashes.resize(n_succ);
    for (std::size_t i = 0; i < n_succ; ++i) {
      succ_hashes[i] = table.hash(succ_keys.data() + i * W);
      table.prefetch(succ_hashes[i]);
    }
    for (std::size_t i = 0; i < n_succ; ++i) {
      auto [id, fresh] = table.intern(succ_keys.data() + i * W, succ_hashes[i]);
      if (fresh && g.keys.size() / W > options.max_states) g.truncated = true;
      g.events.push_back(succ_events[i]);
      g.targets.push_back(id);
    }
    g.flags.push_back(flag);
    g.begin.push_back(g.events.size());
    if (g.truncated) break;
  }
  return g;
}

std::vector<EventId> plant_enabled_events(const ProductGraph& g, StateId s) {
  const std::size_t E = g.alphabet.size();
  std::vector<std::uint32_t> have(E, 0), need(E, 0);
  for (std::size_t c = 0; c < g.num_plants(); ++c) {
    for (EventId e : g.to_global[c]) ++need[e];
    const Automaton& a = *g.components[c];
    for (EventId e : a.out_events(g.component_state(s, c))) ++have[g.to_global[c][e]];
  }
  std::vector<EventId> out;
  for (EventId e = 0; e < E; ++e) {
    if (have[e] == need[e]) out.push_back(e);
  }
  return out;
}

std::string product_state_name(const ProductGraph& g, StateId s, std::size_t components) {
  std::string name;
  for (std::size_t c = 0; c < std::min(components, g.num_components()); ++c) {
    if (c) name += '|';
    name += g.components[c]->state_name(g.component_state(s, c));
  }
  return name;
}

}  // namespace shoal::des
