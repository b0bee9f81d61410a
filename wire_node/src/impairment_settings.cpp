#include "ntvarm/wire/impairment_settings.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ntvarm/wire/random_loss.hpp"

namespace ntvarm::wire {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

[[noreturn]] void bad_value(std::string_view key, std::string_view value, std::string_view expected) {
  throw std::invalid_argument(std::string(key) + ": '" + std::string(value) + "' is not " +
                              std::string(expected));
}

// A finite number at the start of s; the rest (the unit) in `rest`.
bool leading_number(std::string_view s, double& value, std::string_view& rest) {
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (result.ec != std::errc{} || !std::isfinite(value)) return false;
  rest = trim(s.substr(static_cast<std::size_t>(result.ptr - s.data())));
  return true;
}

double parse_number(std::string_view text, std::string_view key) {
  double v = 0.0;
  std::string_view rest;
  if (!leading_number(trim(text), v, rest) || !rest.empty()) bad_value(key, text, "a number");
  return v;
}

std::string format(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

}  // namespace

bool ImpairmentSettings::any_besides_noise() const {
  return delay.delay > 0.0 || delay.jitter > 0.0 || loss > 0.0 || burst.enabled() || duplicate > 0.0 ||
         reorder.probability > 0.0 || rate.enabled();
}

bool ImpairmentSettings::any() const { return any_besides_noise() || noise.active(); }

void ImpairmentSettings::validate() const {
  wire::validate(delay);
  validate_probability(loss, "loss");
  wire::validate(burst);
  validate_probability(duplicate, "duplicate");
  wire::validate(reorder);
  wire::validate(noise);
  wire::validate(rate);
}

std::string ImpairmentSettings::to_text() const {
  const ImpairmentSettings d;
  std::string out;
  const auto add = [&](const char* key, const std::string& value) {
    if (!out.empty()) out += ',';
    out.append(key).append("=").append(value);
  };
  if (delay.delay != d.delay.delay) add("delay", format(delay.delay));
  if (delay.jitter != d.delay.jitter) add("jitter", format(delay.jitter));
  if (delay.distribution != d.delay.distribution) add("distribution", to_string(delay.distribution));
  if (loss != d.loss) add("loss", format(loss));
  if (burst.enter != d.burst.enter) add("burst_enter", format(burst.enter));
  if (burst.exit != d.burst.exit) add("burst_exit", format(burst.exit));
  if (burst.loss_good != d.burst.loss_good) add("burst_loss_good", format(burst.loss_good));
  if (burst.loss_bad != d.burst.loss_bad) add("burst_loss_bad", format(burst.loss_bad));
  if (duplicate != d.duplicate) add("duplicate", format(duplicate));
  if (reorder.probability != d.reorder.probability) add("reorder", format(reorder.probability));
  if (reorder.gap != d.reorder.gap) add("reorder_gap", format(reorder.gap));
  if (noise.q != d.noise.q) add("noise_q", format(noise.q));
  if (noise.qd != d.noise.qd) add("noise_qd", format(noise.qd));
  if (noise.distribution != d.noise.distribution) add("noise_distribution", to_string(noise.distribution));
  if (rate.rate != d.rate.rate) add("rate", format(rate.rate));
  if (rate.burst != d.rate.burst) add("rate_burst", format(rate.burst));
  return out.empty() ? "none" : out;
}

const std::vector<std::string>& setting_keys() {
  static const std::vector<std::string> keys = {"delay",
                                                "jitter",
                                                "distribution",
                                                "loss",
                                                "burst_enter",
                                                "burst_exit",
                                                "burst_loss_good",
                                                "burst_loss_bad",
                                                "duplicate",
                                                "reorder",
                                                "reorder_gap",
                                                "noise_q",
                                                "noise_qd",
                                                "noise_distribution",
                                                "rate",
                                                "rate_burst"};
  return keys;
}

double parse_duration(std::string_view text, double dt, std::string_view key) {
  double v = 0.0;
  std::string_view unit;
  if (!leading_number(trim(text), v, unit))
    bad_value(key, text, "a duration (e.g. 0.002, 2ms, 500us, 5steps)");
  double scale = 1.0;
  if (unit.empty() || unit == "s") {
    scale = 1.0;
  } else if (unit == "ms") {
    scale = 1e-3;
  } else if (unit == "us") {
    scale = 1e-6;
  } else if (unit == "steps" || unit == "step") {
    if (!(dt > 0.0)) throw std::invalid_argument(std::string(key) + ": 'steps' needs a positive dt");
    scale = dt;
  } else {
    bad_value(key, text, "a duration with a unit s, ms, us or steps");
  }
  if (v < 0.0) bad_value(key, text, "a non-negative duration");
  return v * scale;
}

double parse_probability(std::string_view text, std::string_view key) {
  double v = 0.0;
  std::string_view unit;
  if (!leading_number(trim(text), v, unit)) bad_value(key, text, "a probability (e.g. 0.05 or 5%)");
  if (unit == "%") {
    v /= 100.0;
  } else if (!unit.empty()) {
    bad_value(key, text, "a probability (e.g. 0.05 or 5%)");
  }
  if (v < 0.0 || v > 1.0) bad_value(key, text, "a probability in [0, 1]");
  return v;
}

void apply_setting(ImpairmentSettings& s, std::string_view key, std::string_view value, double dt) {
  value = trim(value);
  if (key == "delay") {
    s.delay.delay = parse_duration(value, dt, key);
  } else if (key == "jitter") {
    s.delay.jitter = parse_duration(value, dt, key);
  } else if (key == "distribution") {
    s.delay.distribution = parse_distribution(value, key);
  } else if (key == "loss") {
    s.loss = parse_probability(value, key);
  } else if (key == "burst_enter") {
    s.burst.enter = parse_probability(value, key);
  } else if (key == "burst_exit") {
    s.burst.exit = parse_probability(value, key);
  } else if (key == "burst_loss_good") {
    s.burst.loss_good = parse_probability(value, key);
  } else if (key == "burst_loss_bad") {
    s.burst.loss_bad = parse_probability(value, key);
  } else if (key == "duplicate") {
    s.duplicate = parse_probability(value, key);
  } else if (key == "reorder") {
    s.reorder.probability = parse_probability(value, key);
  } else if (key == "reorder_gap") {
    s.reorder.gap = parse_duration(value, dt, key);
  } else if (key == "noise_q") {
    s.noise.q = parse_number(value, key);
  } else if (key == "noise_qd") {
    s.noise.qd = parse_number(value, key);
  } else if (key == "noise_distribution") {
    s.noise.distribution = parse_distribution(value, key);
  } else if (key == "rate") {
    s.rate.rate = parse_number(value, key);
  } else if (key == "rate_burst") {
    s.rate.burst = parse_number(value, key);
  } else {
    std::string list;
    for (const auto& k : setting_keys()) {
      if (!list.empty()) list += ", ";
      list += k;
    }
    throw std::invalid_argument("unknown impairment '" + std::string(key) + "' (known: " + list + ")");
  }
}

void apply_settings(ImpairmentSettings& settings, std::string_view text, double dt) {
  ImpairmentSettings s = settings;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find_first_of(", \t\n", start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view item = text.substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    if (item == "none") {
      s = ImpairmentSettings{};
      continue;
    }
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      throw std::invalid_argument("impairment '" + std::string(item) + "': expected KEY=VALUE");
    }
    apply_setting(s, item.substr(0, eq), item.substr(eq + 1), dt);
  }
  s.validate();
  settings = s;
}

}  // namespace ntvarm::wire
