// Reads the ntvarm messages the page plots from their CDR bytes (XCDR1, final structs, as the server
// forwards them from DDS): the 4-byte encapsulation header, then each field aligned to its size.
export class CdrReader {
  constructor(buffer) {
    this.view = new DataView(buffer);
    this.little = this.view.getUint8(1) === 1;  // 0x0001: CDR_LE
    this.pos = 4;
  }
  align(n) { this.pos = 4 + Math.ceil((this.pos - 4) / n) * n; }
  u32() { this.align(4); const v = this.view.getUint32(this.pos, this.little); this.pos += 4; return v; }
  u64() { this.align(8); const v = this.view.getBigUint64(this.pos, this.little); this.pos += 8; return Number(v); }
  f64() { this.align(8); const v = this.view.getFloat64(this.pos, this.little); this.pos += 8; return v; }
  bool() { const v = this.view.getUint8(this.pos) !== 0; this.pos += 1; return v; }
  string() {
    const n = this.u32();  // length including the terminating NUL
    const bytes = new Uint8Array(this.view.buffer, this.view.byteOffset + this.pos, Math.max(0, n - 1));
    this.pos += n;
    return new TextDecoder().decode(bytes);
  }
  doubles() {
    const n = this.u32();
    const out = new Array(n);
    for (let i = 0; i < n; i++) out[i] = this.f64();
    return out;
  }
}

export const decoders = {
  "ntvarm::msg::JointState": (r) => ({
    robot_id: r.u32(), step: r.u64(), sim_time: r.f64(), source_wall_time_ns: r.u64(),
    q: r.doubles(), qd: r.doubles(), q_true: r.doubles(), qd_true: r.doubles(), flags: r.u32(),
  }),
  "ntvarm::msg::JointCommand": (r) => ({
    robot_id: r.u32(), step: r.u64(), sequence_number: r.u64(), source: r.string(), controller: r.string(),
    source_wall_time_ns: r.u64(), tau: r.doubles(), flags: r.u32(),
  }),
  "ntvarm::msg::Reference": (r) => ({
    robot_id: r.u32(), step: r.u64(), sim_time: r.f64(), q_d: r.doubles(), qd_d: r.doubles(), qdd_d: r.doubles(),
  }),
  "ntvarm::msg::ParameterEstimate": (r) => ({
    robot_id: r.u32(), step: r.u64(), sim_time: r.f64(), estimator: r.string(), parameters: r.doubles(),
    rank: r.u32(), residual: r.f64(), condition_number: r.f64(), valid: r.bool(),
  }),
  "ntvarm::msg::ControllerStatus": (r) => ({
    robot_id: r.u32(), step: r.u64(), active: r.string(), previous: r.string(), switch_count: r.u32(),
    adaptive_state_norm: r.f64(), last_event: r.string(), fallback_active: r.bool(), last_request_id: r.u64(),
    last_request_accepted: r.bool(),
  }),
};
