#pragma once
/// \file frame_worker.hpp
/// Writing frames (PNG files, video encoding) on a thread of its own, so that drawing
/// and simulating go on while a frame is written.

#include "rgba_image.hpp"

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace staples::render {

/// One worker thread and a bounded queue of frames. Frames are written in the order they
/// were pushed; push() waits only while `capacity` frames are queued. Buffers of written
/// frames are recycled through acquire(), so a steady stream allocates nothing.
class FrameWorker {
public:
    /// `write(frame, index)` runs on the worker thread for every frame, index 0, 1, ...
    /// The first exception it throws stops the worker; push() and finish() rethrow it.
    using Write = std::function<void(const RgbaImage& frame, long index)>;

    FrameWorker(std::size_t capacity, Write write);
    /// Finishes (writes every queued frame), swallowing errors: call finish() to see them.
    ~FrameWorker();
    FrameWorker(const FrameWorker&) = delete;
    FrameWorker& operator=(const FrameWorker&) = delete;

    /// An image to draw the next frame into: a recycled buffer when one is free.
    RgbaImage acquire();
    /// Queues `frame`; waits while the queue is full. Throws the worker's error, if any.
    void push(RgbaImage frame);
    /// Waits until every queued frame is written and stops the thread; rethrows the
    /// worker's error. Later calls do nothing (and push() is then a logic error).
    void finish();

    /// Frames written so far.
    long written() const;
    /// The largest number of frames that were ever waiting in the queue.
    std::size_t deepest_queue() const;

private:
    void run();

    const std::size_t capacity_;
    Write write_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<RgbaImage> queue_;
    std::vector<RgbaImage> spare_;
    std::exception_ptr error_;
    bool closing_ = false;
    bool finished_ = false;
    long written_ = 0;
    std::size_t deepest_ = 0;
    std::thread thread_;
};

}  // namespace staples::render
