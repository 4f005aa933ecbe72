#include "frame_sink.hpp"

#include "checkpoint.hpp"

namespace staples {

void FrameSink::save(std::ostream& out) const {
    trigger_.save(out);
    ckpt::put(out, frames_taken());
}

void FrameSink::load(std::istream& in) {
    in >> std::ws;
    if (in.peek() == std::char_traits<char>::eof()) return;  // a checkpoint from before this was saved
    trigger_.load(in);
    resume_frames(static_cast<long>(ckpt::integer(in, 0, 1LL << 62)));
}

}  // namespace staples
