#pragma once
/// \file workspace_lease.h
/// \brief Private to libfacade: the buffers a component keeps from one call to the next, shared by its copies.

#include <memory>
#include <mutex>

namespace facade::detail {

/// The shared workspace while this call holds it, or one of the call's own when another call holds it: concurrent
/// calls stay correct, and a frame loop on one thread reuses the same buffers. \p Workspace has a `mutex`.
template <class Workspace>
class Lease
{
public:
  explicit Lease(Workspace& shared) : lock_(shared.mutex, std::try_to_lock)
  {
    if (!lock_.owns_lock())
      own_ = std::make_unique<Workspace>();
    workspace_ = own_ ? own_.get() : &shared;
  }
  Workspace* operator->() const { return workspace_; }
  Workspace& operator*() const { return *workspace_; }

private:
  std::unique_lock<std::mutex> lock_;
  std::unique_ptr<Workspace> own_;
  Workspace* workspace_ = nullptr;
};

}  // namespace facade::detail
