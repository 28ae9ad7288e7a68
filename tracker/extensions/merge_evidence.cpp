#include "tracker/extensions/merge_evidence.hpp"

#include <algorithm>

#include "tracker/params.hpp"

namespace pltrack {

MergeEvidenceRule MergeEvidenceRule::from(const Params& p) {
  MergeEvidenceRule r;
  r.max_px = p.line_merge_evidence_px;
  r.newest = p.line_merge_evidence_events;
  return r;
}

MergeEvidence merge_evidence(const Line& l, Micros now, const MergeEvidenceRule& rule) {
  MergeEvidence e;
  if (l.id < 0 || l.events.empty()) return e;
  const std::size_t k = std::min<std::size_t>(l.events.size(), static_cast<std::size_t>(rule.newest));
  double sx = 0, sy = 0, age_ms = 0;
  for (const PointEvent* q = l.events.end() - k; q < l.events.end(); ++q) {
    sx += q->x;
    sy += q->y;
    age_ms += ms_since(now, q->t);
  }
  const double n = static_cast<double>(k);
  age_ms /= n;
  e.known = true;
  e.at = {sx / n + age_ms * l.geom.mvx, sy / n + age_ms * l.geom.mvy};
  return e;
}

bool evidence_apart(const LineShape& a, const MergeEvidence& ea, const MergeEvidence& eb,
                    const MergeEvidenceRule& rule) {
  if (!rule.on() || !ea.known || !eb.known) return false;
  const double across = a.ux * (eb.at.x - ea.at.x) + a.uy * (eb.at.y - ea.at.y);
  return (across < 0 ? -across : across) >= rule.max_px;
}

}  // namespace pltrack
