#include "ldvrig/rig/station/run_board.hpp"

namespace ldvrig::rig {

void RunBoard::apply(const nlohmann::json& e) {
  const std::string type = e.at("type").get<std::string>();
  if (type == "run_started") {
    run_ = e;
    run_.erase("type");
    run_.erase("seq");
    run_["outcome"] = nullptr;
    run_["phases"] = nlohmann::json::array();
    run_["measurements"] = nlohmann::json::array();
    run_["progress"] = {{"fraction", 0.0}, {"doing", "starting"}, {"elapsed_s", 0.0}, {"remaining_s", nullptr}};
    return;
  }
  if (run_.is_null()) return;  // nothing to attach it to
  if (type == "phase_started") {
    run_["phases"].push_back({{"name", e.at("name")}, {"outcome", nullptr}, {"started", e.value("started", "")}});
  } else if (type == "phase_ended") {
    nlohmann::json& phases = run_["phases"];
    if (phases.empty() || phases.back()["name"] != e.at("name") || !phases.back()["outcome"].is_null())
      phases.push_back({{"name", e.at("name")}, {"started", e.value("ended", "")}});  // a SKIP has no start
    phases.back()["outcome"] = e.at("outcome");
    phases.back()["ended"] = e.value("ended", "");
    phases.back()["error"] = e.contains("error") ? e["error"] : nlohmann::json(nullptr);
  } else if (type == "measurement") {
    nlohmann::json m = e;
    m.erase("type");
    m.erase("seq");
    run_["measurements"].push_back(m);
  } else if (type == "progress") {
    nlohmann::json p = e;
    p.erase("type");
    p.erase("seq");
    run_["progress"] = p;
  } else if (type == "run_ended") {
    for (const char* key : {"outcome", "why", "ended", "record", "report", "calibration", "failed"})
      if (e.contains(key)) run_[key] = e[key];
  }
}

void RunBoard::publish(nlohmann::json event) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    event["seq"] = ++seq_;
    apply(event);
    events_.push_back(std::move(event));
    while (events_.size() > events_kept_) events_.pop_front();
  }
  changed_.notify_all();
}

RunBoard::Snapshot RunBoard::snapshot() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const bool running = !run_.is_null() && run_["outcome"].is_null();
  return {seq_, {{"run", run_}, {"running", running}}};
}

nlohmann::json RunBoard::run() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return run_;
}

bool RunBoard::running() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return !run_.is_null() && run_["outcome"].is_null();
}

std::optional<std::vector<nlohmann::json>> RunBoard::events_after(std::uint64_t seq, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || seq_ > seq; });
  std::vector<nlohmann::json> out;
  if (closed_ || seq_ <= seq) return out;
  const std::uint64_t first_kept = seq_ - events_.size() + 1;
  if (seq + 1 < first_kept) return std::nullopt;
  for (std::uint64_t s = seq + 1; s <= seq_; ++s) out.push_back(events_[s - first_kept]);
  return out;
}

void RunBoard::close() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool RunBoard::closed() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

}  // namespace ldvrig::rig
