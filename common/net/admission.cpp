#include "common/net/admission.hpp"

#include <stdexcept>

namespace forcelink {

Admission::Admission(AdmissionLimits limits) : limits_(limits) {
  if (limits_.max_peers == 0 || limits_.max_pending == 0 || limits_.max_pending_per_source == 0)
    throw std::invalid_argument("admission limits must be at least 1");
  if (limits_.max_pending > limits_.max_peers)
    throw std::invalid_argument("admission: max_pending exceeds max_peers");
}

Admission::Decision Admission::arrive(std::string_view source) {
  Decision decision;
  // One source spends only its own budget: its oldest pending peer goes first.
  if (const auto it = pending_by_source_.find(source);
      it != pending_by_source_.end() && it->second.size() >= limits_.max_pending_per_source)
    evict_oldest(it->second, decision);
  if (pending_.size() >= limits_.max_pending) evict_oldest(heaviest_source(), decision);
  if (peers_.size() >= limits_.max_peers) {
    if (pending_.empty()) return decision;  // full of established peers: the newcomer is refused
    evict_oldest(heaviest_source(), decision);
  }
  const PeerId id = next_id_++;
  peers_.emplace(id, Peer{std::string(source), true});
  pending_.insert(id);
  pending_by_source_[std::string(source)].insert(id);
  decision.admitted = id;
  return decision;
}

void Admission::evict_oldest(const std::set<PeerId>& candidates, Decision& decision) {
  const PeerId oldest = *candidates.begin();  // callers pass a set they found non-empty
  decision.evicted.push_back(oldest);
  left(oldest);
}

const std::set<Admission::PeerId>& Admission::heaviest_source() const {
  // At most max_pending sources hold pending peers: a scan is cheap, and needs no second index.
  const std::set<PeerId>* heaviest = nullptr;
  for (const auto& [source, ids] : pending_by_source_)
    if (!heaviest || ids.size() > heaviest->size() ||
        (ids.size() == heaviest->size() && *ids.begin() < *heaviest->begin()))
      heaviest = &ids;
  return *heaviest;  // callers ask only while some peer is pending
}

void Admission::established(PeerId id) {
  const auto it = peers_.find(id);
  if (it == peers_.end() || !it->second.pending) return;
  it->second.pending = false;
  forget_pending(id, it->second.source);
}

void Admission::left(PeerId id) {
  const auto it = peers_.find(id);
  if (it == peers_.end()) return;
  if (it->second.pending) forget_pending(id, it->second.source);
  peers_.erase(it);
}

void Admission::forget_pending(PeerId id, const std::string& source) {
  pending_.erase(id);
  const auto it = pending_by_source_.find(source);
  if (it == pending_by_source_.end()) return;
  it->second.erase(id);
  if (it->second.empty()) pending_by_source_.erase(it);  // the map holds only sources with pending peers
}

std::size_t Admission::pending_from(std::string_view source) const {
  const auto it = pending_by_source_.find(source);
  return it == pending_by_source_.end() ? 0 : it->second.size();
}

}  // namespace forcelink
