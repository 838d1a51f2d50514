// Goal detection: seeds, deciders, the goal's case and side (include/naovi/detect/goals.h).
#include "naovi/detect/goals.h"

#include "naovi/detect/white_posts.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace naovi::detect {

const char* toString(GoalDecider d) {
  switch (d) {
    case GoalDecider::Fuzzy:
      return "fuzzy";
    case GoalDecider::Automaton:
      return "automaton";
    case GoalDecider::Statistical:
      return "statistical";
  }
  return "?";
}

const char* toString(GoalPart p) {
  switch (p) {
    case GoalPart::Clutter:
      return "clutter";
    case GoalPart::Post:
      return "post";
    case GoalPart::Crossbar:
      return "crossbar";
  }
  return "?";
}

void checkGoalConfig(const GoalConfig& cfg) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("GoalConfig: " + what); };
  if (cfg.boundarySeedStep < 1) bad("boundarySeedStep must be at least 1, is " + std::to_string(cfg.boundarySeedStep));
  if (cfg.minSeedRun < 1) bad("minSeedRun must be at least 1, is " + std::to_string(cfg.minSeedRun));
  if (cfg.maxGap < 0 || cfg.maxGap > 16) bad("maxGap must be in [0, 16], is " + std::to_string(cfg.maxGap));
  if (cfg.minWidth < 1) bad("minWidth must be at least 1, is " + std::to_string(cfg.minWidth));
  if (cfg.maxRegions < 1) bad("maxRegions must be at least 1, is " + std::to_string(cfg.maxRegions));
  if (cfg.footSearchRows < 0) bad("footSearchRows must not be negative, is " + std::to_string(cfg.footSearchRows));
  if (!(cfg.postDiameter > 0)) bad("postDiameter must be positive");
  if (!(cfg.groundSigmaRows >= 0)) bad("groundSigmaRows must not be negative");
  if (cfg.decider != GoalDecider::Fuzzy && cfg.decider != GoalDecider::Automaton &&
      cfg.decider != GoalDecider::Statistical)
    bad("decider " + std::to_string(static_cast<int>(cfg.decider)) + " is unknown");
  if (cfg.decider == GoalDecider::Statistical && !cfg.model.trained())
    bad("the statistical decider needs a trained model (trainGoalModel)");
  if (cfg.white) checkWhitePostConfig(cfg.whitePosts);
}

namespace {

struct ColourClass {
  GoalPostPercept::Colour colour;
  scan::ClassIndex cls;
};

int colours(const FrameContext& ctx, const GoalConfig& cfg, ColourClass out[2]) {
  int n = 0;
  if (cfg.yellow && ctx.ids.yellow) out[n++] = {GoalPostPercept::Colour::Yellow, ctx.ids.yellow};
  if (cfg.blue && ctx.ids.blue) out[n++] = {GoalPostPercept::Colour::Blue, ctx.ids.blue};
  return n;  // white posts have their own detector (white_posts.h), see detectWhitePosts
}

bool usable(const FrameContext& ctx) {
  return ctx.image && ctx.image->valid() && ctx.lut && ctx.boundary &&
         ctx.boundary->status == scan::FieldBoundary::Status::Found;
}

GroundPoint groundOf(const FrameContext& ctx, const GoalConfig& cfg, double u, double v) {
  GroundPoint g;
  if (!ctx.camera) return g;
  const auto p = ctx.camera->imageToGround(u, v);
  if (!p) return g;
  g.valid = true;
  g.position = *p;
  const auto q = ctx.camera->imageToGround(u, v - cfg.groundSigmaRows);
  g.sigma = q ? (*q - *p).norm() : p->norm();
  return g;
}

}  // namespace

void goalSeedsFromScanlines(const FrameContext& ctx, const GoalConfig& cfg, std::vector<GoalSeed>& out) {
  if (!ctx.scan || !usable(ctx)) return;
  ColourClass cc[2];
  const int n = colours(ctx, cfg, cc);
  if (n == 0) return;
  const scan::Run* runs = ctx.scan->runs();
  for (int i = 0; i < ctx.scan->runCount(); ++i) {
    const scan::Run& r = runs[i];
    if (r.level != 1 || r.end - r.start < cfg.minSeedRun) continue;
    for (int k = 0; k < n; ++k)
      if (r.cls == cc[k].cls) out.push_back({r.u, (r.start + r.end - 1) / 2, r.cls});
  }
  if (cfg.boundarySeedRows < 0) return;
  // The row along the boundary: a seed in the middle of every run of a goal class.
  const ImageView& img = *ctx.image;
  const color::Classifier& lut = *ctx.lut;
  scan::ClassIndex cur = 0;
  int start = 0, startV = 0;
  for (int u = 0; u <= img.width; u += cfg.boundarySeedStep) {
    scan::ClassIndex c = 0;
    int v = 0;
    if (u < img.width) {
      v = static_cast<int>(ctx.boundary->at(u + 0.5)) - cfg.boundarySeedRows;
      if (v >= 0 && v < img.height)
        c = static_cast<scan::ClassIndex>(lut.classIndex(img.y(u, v), img.cb(u, v), img.cr(u, v)));
    }
    if (c == cur) continue;
    if (cur != 0) {
      for (int k = 0; k < n; ++k)
        if (cur == cc[k].cls) {
          const int mid =
              start + ((u - cfg.boundarySeedStep - start) / (2 * cfg.boundarySeedStep)) * cfg.boundarySeedStep;
          const int mv = static_cast<int>(ctx.boundary->at(mid + 0.5)) - cfg.boundarySeedRows;
          out.push_back({mid, mv >= 0 && mv < img.height ? mv : startV, cur});
        }
    }
    cur = c;
    start = u;
    startV = v;
  }
}

namespace goals_detail {

void decide(const GoalConfig& cfg, GoalRegion& r) {
  switch (cfg.decider) {
    case GoalDecider::Fuzzy:
      r.part = classifyFuzzy(r.features, &r.score);
      break;
    case GoalDecider::Automaton:
      r.part = classifyAutomaton(r.features);
      r.score = 1;
      break;
    case GoalDecider::Statistical:
      r.part = classifyStatistical(cfg.model, r.features, &r.score);
      break;
  }
}

void assemble(const FrameContext& ctx, const GoalConfig& cfg, GoalPostPercept::Colour colour,
              std::vector<GoalRegion*>& regions, GoalResult& out) {
  // Posts by size: at most two (a goal has two), the tallest first.
  GoalRegion* posts[2] = {nullptr, nullptr};
  const GoalRegion* bar = nullptr;
  for (GoalRegion* r : regions) {
    if (r->part == GoalPart::Crossbar) {
      if (!bar || r->width > bar->width) bar = r;
      continue;
    }
    if (r->part != GoalPart::Post) continue;
    const int h = r->vBottom - r->vTop;
    // Two regions on one post (split by a gap): keep the taller.
    bool merged = false;
    for (GoalRegion*& p : posts)
      if (p && std::abs(p->uCentre - r->uCentre) < std::max(p->width, r->width)) {
        if (h > p->vBottom - p->vTop) p = r;
        merged = true;
      }
    if (merged) continue;
    if (!posts[0] || h > posts[0]->vBottom - posts[0]->vTop) {
      posts[1] = posts[0];
      posts[0] = r;
    } else if (!posts[1] || h > posts[1]->vBottom - posts[1]->vTop) {
      posts[1] = r;
    }
  }
  const int nPosts = (posts[0] ? 1 : 0) + (posts[1] ? 1 : 0);
  if (nPosts == 2 && posts[0]->uCentre > posts[1]->uCentre) std::swap(posts[0], posts[1]);
  GoalPercept goal;
  goal.colour = colour;
  bool crossbarSeen = bar != nullptr;
  for (int i = 0; i < nPosts; ++i) {
    GoalRegion& r = *posts[i];
    GoalPostPercept p;
    p.colour = colour;
    if (nPosts == 2) {
      p.side = i == 0 ? GoalPostPercept::Side::Left : GoalPostPercept::Side::Right;
    } else {
      // One post: the crossbar leaves its top towards the goal's other post.
      const int tol = std::max(3, r.width);
      bool barRight = r.barRight >= 2 * r.width, barLeft = r.barLeft >= 2 * r.width;
      if (bar && bar->vTop <= r.vTop + tol && bar->vBottom + tol >= r.vTop) {
        barRight = barRight || bar->uCentre > r.uCentre + r.width;
        barLeft = barLeft || bar->uCentre < r.uCentre - r.width;
      }
      if (barRight != barLeft) p.side = barRight ? GoalPostPercept::Side::Left : GoalPostPercept::Side::Right;
      crossbarSeen = crossbarSeen || barRight || barLeft;
    }
    p.uBase = r.uCentre;
    p.vBase = r.vBottom + 1;
    p.uTop = r.uCentre;
    p.vTop = r.vTop;
    p.width = r.width;
    p.baseVisible = !r.bottomCut;
    if (p.baseVisible) p.ground = groundOf(ctx, cfg, p.uBase, p.vBase);
    out.posts.push_back(p);
    if (p.baseVisible && (r.below == ctx.ids.green || r.below == ctx.ids.white) && r.below != 0) {
      GoalBasePoint b;
      b.colour = colour;
      b.below = r.below == ctx.ids.green ? GoalBasePoint::Below::Green : GoalBasePoint::Below::White;
      b.u = p.uBase;
      b.v = p.vBase;
      b.ground = p.ground;
      out.basePoints.push_back(b);
    }
  }
  if (nPosts == 2)
    goal.kase = GoalPercept::Case::WholeGoal;
  else if (nPosts == 1)
    goal.kase = crossbarSeen ? GoalPercept::Case::PostAndCrossbar : GoalPercept::Case::OnePost;
  else
    goal.kase = crossbarSeen ? GoalPercept::Case::CrossbarOnly : GoalPercept::Case::Nothing;
  out.goals.push_back(goal);
}

}  // namespace goals_detail

namespace {

// The white posts of the modern fields: WhitePostDetector on the image itself (no colour table, no
// boundary, no seeds needed); two posts are the goal's left and right post by their order. One
// detector per thread keeps its buffers from frame to frame (no per-frame allocation once grown).
void detectWhitePosts(const FrameContext& ctx, const GoalConfig& cfg, GoalResult& out) {
  if (!ctx.image) return;
  thread_local WhitePostDetector det;
  det.setConfig(cfg.whitePosts);
  const std::vector<WhitePost>& found = det.detect(*ctx.image);
  GoalPercept goal;
  goal.colour = GoalPostPercept::Colour::White;
  const std::size_t first = out.posts.size();
  for (const WhitePost& w : found) {
    GoalPostPercept p;
    p.colour = GoalPostPercept::Colour::White;
    p.uBase = w.uBase;
    p.vBase = w.vBase;
    p.uTop = w.uBase;
    p.vTop = w.vTop;
    p.width = w.width;
    p.baseVisible = true;
    p.ground = groundOf(ctx, cfg, p.uBase, p.vBase);
    out.posts.push_back(p);
    GoalBasePoint b;
    b.colour = p.colour;
    b.below = GoalBasePoint::Below::Green;
    b.u = p.uBase;
    b.v = p.vBase;
    b.ground = p.ground;
    out.basePoints.push_back(b);
  }
  if (found.size() == 2) {
    const bool firstLeft = out.posts[first].uBase < out.posts[first + 1].uBase;
    out.posts[first].side = firstLeft ? GoalPostPercept::Side::Left : GoalPostPercept::Side::Right;
    out.posts[first + 1].side = firstLeft ? GoalPostPercept::Side::Right : GoalPostPercept::Side::Left;
  }
  goal.kase = found.empty()       ? GoalPercept::Case::Nothing
              : found.size() == 1 ? GoalPercept::Case::OnePost
                                  : GoalPercept::Case::WholeGoal;
  out.goals.push_back(goal);
}

}  // namespace

GoalResult detectGoalsFromSeeds(const FrameContext& ctx, const GoalConfig& cfg, const std::vector<GoalSeed>& seeds) {
  checkGoalConfig(cfg);
  GoalResult out;
  ColourClass cc[2];
  const int n = ctx.lut ? colours(ctx, cfg, cc) : 0;
  if (ctx.image && !ctx.image->valid()) throw std::invalid_argument("detectGoals: the image view is not valid");
  if (ctx.camera && ctx.image &&
      (ctx.camera->intrinsics().width != ctx.image->width || ctx.camera->intrinsics().height != ctx.image->height))
    throw std::invalid_argument("detectGoals: image " + std::to_string(ctx.image->width) + "x" +
                                std::to_string(ctx.image->height) + " does not match the camera's " +
                                std::to_string(ctx.camera->intrinsics().width) + "x" +
                                std::to_string(ctx.camera->intrinsics().height));
  for (int k = 0; k < n; ++k) {
    std::vector<GoalRegion*> mine;
    const std::size_t first = out.regions.size();
    if (usable(ctx)) {
      for (const GoalSeed& s : seeds) {
        if (s.cls != cc[k].cls) continue;
        if (static_cast<int>(out.regions.size() - first) >= cfg.maxRegions) break;
        bool inside = false;
        for (std::size_t i = first; i < out.regions.size() && !inside; ++i) {
          const GoalRegion& r = out.regions[i];
          inside = s.u >= r.uLeft - cfg.maxGap && s.u <= r.uRight + cfg.maxGap && s.v >= r.vTop - cfg.maxGap &&
                   s.v <= r.vBottom + cfg.maxGap;
        }
        if (inside) continue;
        GoalRegion r;
        if (!goals_detail::growRegion(ctx, cfg, s, r)) continue;
        r.colour = cc[k].colour;
        goals_detail::decide(cfg, r);
        out.regions.push_back(r);
      }
    }
    for (std::size_t i = first; i < out.regions.size(); ++i) mine.push_back(&out.regions[i]);
    goals_detail::assemble(ctx, cfg, cc[k].colour, mine, out);
  }
  if (cfg.white) detectWhitePosts(ctx, cfg, out);
  return out;
}

GoalResult detectGoals(const FrameContext& ctx, const GoalConfig& cfg) {
  checkGoalConfig(cfg);
  std::vector<GoalSeed> seeds;
  goalSeedsFromScanlines(ctx, cfg, seeds);
  return detectGoalsFromSeeds(ctx, cfg, seeds);
}

void detectGoals(const FrameContext& ctx, const GoalConfig& cfg, Percepts& percepts) {
  const GoalResult r = detectGoals(ctx, cfg);
  percepts.goalPosts.insert(percepts.goalPosts.end(), r.posts.begin(), r.posts.end());
  percepts.goals.insert(percepts.goals.end(), r.goals.begin(), r.goals.end());
}

}  // namespace naovi::detect
