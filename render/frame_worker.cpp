#include "frame_worker.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace staples::render {

FrameWorker::FrameWorker(std::size_t capacity, Write write)
    : capacity_(std::max<std::size_t>(1, capacity)), write_(std::move(write)) {
    thread_ = std::thread([this] { run(); });
}

FrameWorker::~FrameWorker() {
    try {
        finish();
    } catch (...) {
        // finish() reports the worker's error when called directly.
    }
}

RgbaImage FrameWorker::acquire() {
    std::lock_guard lock(mutex_);
    if (spare_.empty()) return {};
    RgbaImage image = std::move(spare_.back());
    spare_.pop_back();
    return image;
}

void FrameWorker::push(RgbaImage frame) {
    std::unique_lock lock(mutex_);
    if (finished_ || closing_) throw std::logic_error("frame pushed to a finished frame worker");
    changed_.wait(lock, [this] { return error_ || queue_.size() < capacity_; });
    if (error_) std::rethrow_exception(error_);
    queue_.push_back(std::move(frame));
    deepest_ = std::max(deepest_, queue_.size());
    changed_.notify_all();
}

void FrameWorker::finish() {
    {
        std::lock_guard lock(mutex_);
        if (finished_) return;
        closing_ = true;
        changed_.notify_all();
    }
    if (thread_.joinable()) thread_.join();
    std::lock_guard lock(mutex_);
    finished_ = true;
    if (error_) std::rethrow_exception(error_);
}

long FrameWorker::written() const {
    std::lock_guard lock(mutex_);
    return written_;
}

std::size_t FrameWorker::deepest_queue() const {
    std::lock_guard lock(mutex_);
    return deepest_;
}

void FrameWorker::run() {
    while (true) {
        RgbaImage frame;
        long index = 0;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [this] { return closing_ || !queue_.empty(); });
            if (queue_.empty()) return;  // closing, and everything is written
            frame = std::move(queue_.front());
            queue_.pop_front();
            index = written_;
        }
        try {
            write_(frame, index);
        } catch (...) {
            std::lock_guard lock(mutex_);
            error_ = std::current_exception();
            queue_.clear();
            changed_.notify_all();
            return;
        }
        std::lock_guard lock(mutex_);
        ++written_;
        // Keep a few buffers for acquire(); more would only hold memory.
        if (spare_.size() < capacity_ + 2) spare_.push_back(std::move(frame));
        changed_.notify_all();
    }
}

}  // namespace staples::render
