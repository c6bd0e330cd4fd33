// The realizer clock as the page estimates it.
//
// Each pose frame carries the realizer time it was computed for and arrives some delay later, so
// (local arrival - frame time) = offset + delay with delay >= 0: the smallest value seen is the
// best estimate of the offset (the frame that waited least), as in NTP's minimum-delay filter
// (Mills, RFC 5905 section 10). The minimum is taken over a sliding window so that a drifting
// clock or a server restart is followed within the window.

const kWindow = 300;  // samples (10 s of pose frames at 30 fps)

export class ServerClock {
  constructor(now = () => performance.now() / 1000) {
    this.now_ = now;
    this.samples_ = [];
    this.offset_s = null;  // local seconds minus realizer seconds; null before any sample
  }

  // A realizer time known to be current when it arrived (the hello, a pong, a pose frame).
  observe(server_time_s) {
    const sample = this.now_() - server_time_s;
    this.samples_.push(sample);
    if (this.samples_.length > kWindow) {
      const dropped = this.samples_.shift();
      if (dropped === this.offset_s) this.offset_s = Math.min(...this.samples_);
    }
    if (this.offset_s === null || sample < this.offset_s) this.offset_s = sample;
  }

  // Forgets every sample: a new connection may be to a restarted server.
  reset() {
    this.samples_ = [];
    this.offset_s = null;
  }

  known() { return this.offset_s !== null; }

  // The realizer time now (seconds), or null before any sample.
  serverNow() {
    return this.offset_s === null ? null : this.now_() - this.offset_s;
  }
}
