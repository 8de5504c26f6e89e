// Timestamp queries per pass, read back frames later (gpu_timer.h).
#include "vvrt/engine/gl/gpu_timer.h"

#include <glad/gl.h>

#include <algorithm>

namespace vvrt::gl {

GpuTimer::GpuTimer(int depth) {
  GLint bits = 0;
  glGetQueryiv(GL_TIMESTAMP, GL_QUERY_COUNTER_BITS, &bits);
  // A failed query (a context without timer queries) leaves an error: take it off the queue so
  // the next check does not blame its own call.
  while (glGetError() != GL_NO_ERROR) {
  }
  available_ = bits > 0;
  slots_.resize(std::size_t(std::max(2, depth)));
}

GpuTimer::~GpuTimer() {
  for (Slot& s : slots_) {
    if (!s.queries.empty()) glDeleteQueries(GLsizei(s.queries.size()), s.queries.data());
  }
}

bool GpuTimer::ready(const Slot& slot) const {
  // Queries finish in order: the frame's last timestamp being there means all are.
  GLuint64 available = 0;
  glGetQueryObjectui64v(slot.queries[1], GL_QUERY_RESULT_AVAILABLE, &available);
  return available != 0;
}

GpuTimer::FrameTimes GpuTimer::read(const Slot& slot) const {
  FrameTimes t;
  t.frame = slot.frame;
  auto stamp = [](GLuint q) {
    GLuint64 v = 0;
    glGetQueryObjectui64v(q, GL_QUERY_RESULT, &v);
    return v;
  };
  const GLuint64 start = stamp(slot.queries[0]), end = stamp(slot.queries[1]);
  t.totalMs = end > start ? double(end - start) * 1e-6 : 0.0;
  for (int pair = 0; pair < slot.used; ++pair) {
    if (!slot.ended[std::size_t(pair)]) continue;
    const GLuint64 a = stamp(slot.queries[std::size_t(2 + 2 * pair)]);
    const GLuint64 b = stamp(slot.queries[std::size_t(3 + 2 * pair)]);
    const int pass = slot.passOfPair[std::size_t(pair)];
    if (b > a) t.ms[std::size_t(pass)] += double(b - a) * 1e-6;
  }
  return t;
}

void GpuTimer::beginFrame(std::uint64_t frame) {
  if (!available_) return;
  if (inFrame_) endFrame();
  current_ = (current_ + 1) % slots_.size();
  Slot& slot = slots_[current_];
  if (slot.pending) {
    // Its results are due by now; if they are still not there, drop the frame rather than wait.
    if (ready(slot)) done_.push_back(read(slot));
    else ++dropped_;
    slot.pending = false;
  }
  if (slot.queries.empty()) {
    slot.queries.resize(2 + 2 * kMaxPairs);
    glGenQueries(GLsizei(slot.queries.size()), slot.queries.data());
    // Each name made an object now (a name is one only once a query has used it): what the ring
    // holds is then there from its first frame, and a leak check counting live queries
    // (glIsQuery, the exhibit's soak test) does not see it grow as later frames first use more
    // pairs (the headset's eyes and mirror on some frames, not on others).
    for (const GLuint q : slot.queries) glQueryCounter(q, GL_TIMESTAMP);
  }
  slot.frame = frame;
  slot.used = 0;
  slot.passOfPair.assign(kMaxPairs, 0);
  slot.ended.assign(kMaxPairs, false);
  glQueryCounter(slot.queries[0], GL_TIMESTAMP);
  inFrame_ = true;
}

int GpuTimer::beginPass(int pass) {
  if (!inFrame_ || pass < 0 || pass >= kMaxPasses) return -1;
  Slot& slot = slots_[current_];
  if (slot.used >= kMaxPairs) return -1;
  const int pair = slot.used++;
  slot.passOfPair[std::size_t(pair)] = pass;
  glQueryCounter(slot.queries[std::size_t(2 + 2 * pair)], GL_TIMESTAMP);
  return pair;
}

void GpuTimer::endPass(int pair) {
  if (!inFrame_) return;
  Slot& slot = slots_[current_];
  if (pair < 0 || pair >= slot.used || slot.ended[std::size_t(pair)]) return;
  glQueryCounter(slot.queries[std::size_t(3 + 2 * pair)], GL_TIMESTAMP);
  slot.ended[std::size_t(pair)] = true;
}

void GpuTimer::endFrame() {
  if (!inFrame_) return;
  Slot& slot = slots_[current_];
  glQueryCounter(slot.queries[1], GL_TIMESTAMP);
  slot.pending = true;
  inFrame_ = false;
}

std::vector<GpuTimer::FrameTimes> GpuTimer::collect() {
  std::vector<FrameTimes> out = std::move(done_);
  done_.clear();
  if (!available_) return out;
  // The pending slots, oldest first (the one after current_ is the oldest).
  for (std::size_t k = 1; k <= slots_.size(); ++k) {
    Slot& slot = slots_[(current_ + k) % slots_.size()];
    if (!slot.pending) continue;
    if (!ready(slot)) break;  // later ones are not ready either
    out.push_back(read(slot));
    slot.pending = false;
  }
  std::sort(out.begin(), out.end(), [](const FrameTimes& a, const FrameTimes& b) { return a.frame < b.frame; });
  return out;
}

}  // namespace vvrt::gl
