// Which limit binds each stage, as the plan JSON's stages say it ("limited_by": [{limit,
// from_s, to_s}]) and as `pickplace plan` prints it: the time at each limit summed, in the order
// the limits first bind, "limited by j3 acceleration 1.330 s, j3 velocity 1.500 s".

/// The stage's spans [{limit, from_s, to_s}] summed per limit: [{limit, seconds}].
export function limitTotals(spans) {
  const totals = [];
  for (const span of spans ?? []) {
    let entry = totals.find((e) => e.limit === span.limit);
    if (!entry) {
      entry = { limit: span.limit, seconds: 0 };
      totals.push(entry);
    }
    entry.seconds += span.to_s - span.from_s;
  }
  return totals;
}

/// "limited by j3 acceleration 1.330 s, j3 velocity 1.500 s"; a limit reached at one instant
/// only says "at its peak"; '' for a stage no limit binds (a grip, a wait).
export function limitsText(spans) {
  const parts = limitTotals(spans).map((e) =>
    e.seconds > 0 ? `${e.limit} ${e.seconds.toFixed(3)} s` : `${e.limit} at its peak`,
  );
  return parts.length === 0 ? '' : `limited by ${parts.join(', ')}`;
}
