#include "trigger.hpp"

#include "checkpoint.hpp"

#include <algorithm>
#include <cmath>

namespace staples {

struct Trigger::Node {
    enum class Kind { never, always, start, leg_end, stop, every, window, any, all, none };
    Kind kind = Kind::never;
    Clock clock = Clock::time;
    double period = 0.0, lo = 0.0, hi = 0.0;
    // The grid of `every`: its origin, the last slot fired, the clock at the last ask.
    bool has_origin = false;
    double origin = 0.0;
    long long slot = 0;
    long long skipped = 0;  // grid points the last fire passed over
    bool has_prev = false;
    double prev = 0.0;
    double wall_last = 0.0;  // clock wall: when the trigger last fired
    std::vector<std::unique_ptr<Node>> parts;

    std::unique_ptr<Node> clone() const {
        auto n = std::make_unique<Node>();
        n->kind = kind;
        n->clock = clock;
        n->period = period;
        n->lo = lo;
        n->hi = hi;
        n->has_origin = has_origin;
        n->origin = origin;
        n->slot = slot;
        n->skipped = skipped;
        n->has_prev = has_prev;
        n->prev = prev;
        n->wall_last = wall_last;
        for (const auto& p : parts) n->parts.push_back(p->clone());
        return n;
    }

    static double value(Clock c, const Moment& m) {
        switch (c) {
            case Clock::time: return m.time;
            case Clock::strain: return m.strain;
            case Clock::abs_strain: return std::abs(m.strain);
            case Clock::phi: return m.phi;
            case Clock::wall: return m.wall;
        }
        return m.time;
    }

    bool ask(const Moment& m) {
        switch (kind) {
            case Kind::never: return false;
            case Kind::always: return true;
            case Kind::start: return m.start;
            case Kind::leg_end: return m.leg_end;
            case Kind::stop: return m.stop;
            case Kind::window: {
                const double v = value(clock, m);
                return v >= lo && v <= hi;
            }
            case Kind::every: return ask_grid(m);
            case Kind::any: {
                bool fired = false;
                for (auto& p : parts) fired = p->ask(m) || fired;  // every part keeps its grid
                return fired;
            }
            case Kind::all:
                for (auto& p : parts)
                    if (!p->ask(m)) return false;
                return !parts.empty();
            case Kind::none:
                for (auto& p : parts)
                    if (p->ask(m)) return false;
                return true;
        }
        return false;
    }

    bool ask_grid(const Moment& m) {
        if (!(period > 0)) return false;
        const double v = value(clock, m);
        if (clock == Clock::wall) return v - wall_last >= period;
        skipped = 0;
        if (!has_origin) {
            has_origin = true;
            origin = v;
            slot = 0;
            has_prev = true;
            prev = v;
            return true;
        }
        const double moved = has_prev ? std::abs(v - prev) : 0.0;
        const double slack = 1e-6 * (moved > 0 ? std::min(period, moved) : period);
        has_prev = true;
        prev = v;
        const double k = std::floor((std::abs(v - origin) + slack) / period);
        if (!(k > static_cast<double>(slot))) return false;
        skipped = static_cast<long long>(k) - slot - 1;
        slot = static_cast<long long>(k);
        return true;
    }

    void fired(const Moment& m) {
        if (kind == Kind::every && clock == Clock::wall) wall_last = m.wall;
        for (auto& p : parts) p->fired(m);
    }

    double next_time() const {
        if (kind == Kind::every && clock == Clock::time && has_origin && period > 0)
            return origin + static_cast<double>(slot + 1) * period;
        double t = INFINITY;
        if (kind == Kind::none) return t;
        for (const auto& p : parts) t = std::min(t, p->next_time());
        return t;
    }

    bool can_fire() const {
        switch (kind) {
            case Kind::never: return false;
            case Kind::every: return period > 0;
            case Kind::any:
                for (const auto& p : parts)
                    if (p->can_fire()) return true;
                return false;
            case Kind::all:
                if (parts.empty()) return false;
                for (const auto& p : parts)
                    if (!p->can_fire()) return false;
                return true;
            default: return true;
        }
    }

    void save(std::ostream& out) const {
        if (kind == Kind::every && clock != Clock::wall) {
            ckpt::put(out, has_origin);
            ckpt::put(out, origin);
            ckpt::put(out, slot);
            ckpt::put(out, has_prev);
            ckpt::put(out, prev);
        }
        for (const auto& p : parts) p->save(out);
    }

    void load(std::istream& in) {
        if (kind == Kind::every && clock != Clock::wall) {
            ckpt::get(in, has_origin);
            origin = ckpt::real(in);
            slot = ckpt::integer(in, 0, 1LL << 62);
            ckpt::get(in, has_prev);
            prev = ckpt::real(in);
        }
        for (auto& p : parts) p->load(in);
    }
};

namespace {
using Node = Trigger::Node;
std::unique_ptr<Node> node(Node::Kind kind) {
    auto n = std::make_unique<Node>();
    n->kind = kind;
    return n;
}
}  // namespace

Trigger::Trigger() : node_(node(Node::Kind::never)) {}
Trigger::Trigger(std::unique_ptr<Node> n) : node_(std::move(n)) {}
Trigger::Trigger(const Trigger& other) : node_(other.node_->clone()) {}
Trigger& Trigger::operator=(const Trigger& other) {
    if (this != &other) node_ = other.node_->clone();
    return *this;
}
Trigger::Trigger(Trigger&&) noexcept = default;
Trigger& Trigger::operator=(Trigger&&) noexcept = default;
Trigger::~Trigger() = default;

Trigger Trigger::never() { return Trigger(node(Node::Kind::never)); }
Trigger Trigger::always() { return Trigger(node(Node::Kind::always)); }
Trigger Trigger::at_start() { return Trigger(node(Node::Kind::start)); }
Trigger Trigger::at_leg_end() { return Trigger(node(Node::Kind::leg_end)); }
Trigger Trigger::at_stop() { return Trigger(node(Node::Kind::stop)); }

Trigger Trigger::every(Clock clock, double period) {
    auto n = node(Node::Kind::every);
    n->clock = clock;
    n->period = period;
    return Trigger(std::move(n));
}

Trigger Trigger::every(Clock clock, double period, double origin) {
    Trigger t = every(clock, period);
    t.node_->has_origin = true;
    t.node_->origin = origin;
    return t;
}

Trigger Trigger::window(Clock clock, double lo, double hi) {
    auto n = node(Node::Kind::window);
    n->clock = clock;
    n->lo = lo;
    n->hi = hi;
    return Trigger(std::move(n));
}

Trigger Trigger::any_of(std::vector<Trigger> parts) {
    auto n = node(Node::Kind::any);
    for (auto& p : parts) n->parts.push_back(std::move(p.node_));
    return Trigger(std::move(n));
}

Trigger Trigger::all_of(std::vector<Trigger> parts) {
    auto n = node(Node::Kind::all);
    for (auto& p : parts) n->parts.push_back(std::move(p.node_));
    return Trigger(std::move(n));
}

Trigger Trigger::none_of(Trigger event) {
    auto n = node(Node::Kind::none);
    n->parts.push_back(std::move(event.node_));
    return Trigger(std::move(n));
}

bool Trigger::operator()(const Moment& m) {
    const bool fired = node_->ask(m);
    if (fired) node_->fired(m);
    return fired;
}

double Trigger::next_time() const { return node_->next_time(); }
bool Trigger::can_fire() const { return node_->can_fire(); }
long long Trigger::skipped() const { return node_->kind == Node::Kind::every ? node_->skipped : 0; }
void Trigger::save(std::ostream& out) const { node_->save(out); }
void Trigger::load(std::istream& in) { node_->load(in); }

}  // namespace staples
