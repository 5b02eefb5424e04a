// The stage list's "limited by" line (stage_limits.js), as `pickplace plan` prints it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { limitTotals, limitsText } from '../../src/stage_limits.js';

test('spans of the same limit are summed, in the order the limits first bind', () => {
  const spans = [
    { limit: 'j3 acceleration', from_s: 0.001, to_s: 0.666 },
    { limit: 'j3 velocity', from_s: 0.666, to_s: 2.166 },
    { limit: 'j3 acceleration', from_s: 2.168, to_s: 2.833 },
  ];
  const totals = limitTotals(spans);
  assert.deepEqual(
    totals.map((e) => e.limit),
    ['j3 acceleration', 'j3 velocity'],
  );
  assert.ok(Math.abs(totals[0].seconds - 1.33) < 1e-12);
  assert.equal(limitsText(spans), 'limited by j3 acceleration 1.330 s, j3 velocity 1.500 s');
});

test('a limit reached at one instant is at its peak; no limit, no text', () => {
  assert.equal(
    limitsText([{ limit: 'TCP speed', from_s: 1.2, to_s: 1.2 }]),
    'limited by TCP speed at its peak',
  );
  assert.equal(limitsText([]), '');
  assert.equal(limitsText(undefined), '');
});
