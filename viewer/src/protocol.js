// The wire formats of docs/SERVER.md that the page reads: binary pose frames, feedback lines.

const kMagic = 0x534f5041;  // "APOS" read as a little-endian u32
const kHeaderBytes = 20;

// Reads a pose frame's header and finds each character block. Returns null when the buffer is
// not a whole pose frame (wrong magic, truncated, a block that overruns the buffer): the page
// counts it and draws nothing from it. Character i's block starts at `blocks[i].offset`.
export function readPoseFrame(buffer) {
  if (buffer.byteLength < kHeaderBytes) return null;
  const view = new DataView(buffer);
  if (view.getUint32(0, true) !== kMagic) return null;
  const frame = view.getUint32(4, true);
  const time_s = view.getFloat64(8, true);
  const count = view.getUint16(16, true);
  const blocks = [];
  let offset = kHeaderBytes;
  for (let c = 0; c < count; ++c) {
    if (offset + 4 > buffer.byteLength) return null;
    const bones = view.getUint16(offset, true);
    const morphs = view.getUint16(offset + 2, true);
    const size = 4 + 16 * bones + 12 + 4 * morphs;
    if (offset + size > buffer.byteLength) return null;
    blocks.push({ offset, bones, morphs });
    offset += size;
  }
  return { view, frame, time_s, blocks };
}

// Applies one character block to its bound nodes: rotation i to nodes[i], the translation to the
// hips node, morph weight k to morph slot k. Bones or morphs beyond what the character was bound
// with (a frame that disagrees with the hello) are skipped, not guessed.
export function applyCharacterBlock(view, block, binding) {
  let p = block.offset + 4;
  const bones = Math.min(block.bones, binding.nodes.length);
  for (let i = 0; i < block.bones; ++i, p += 16) {
    if (i >= bones) continue;
    const node = binding.nodes[i];
    if (!node) continue;
    node.quaternion.set(view.getFloat32(p, true), view.getFloat32(p + 4, true),
                        view.getFloat32(p + 8, true), view.getFloat32(p + 12, true));
  }
  if (binding.hips) {
    binding.hips.position.set(view.getFloat32(p, true), view.getFloat32(p + 4, true),
                              view.getFloat32(p + 8, true));
  }
  p += 12;
  const morphs = Math.min(block.morphs, binding.morphs.length);
  for (let k = 0; k < morphs; ++k, p += 4) {
    const slot = binding.morphs[k];
    const w = view.getFloat32(p, true);
    for (const mesh of slot.meshes) mesh.morphTargetInfluences[slot.index] = w;
  }
}

// A feedback element's kind and the attributes the page uses: id, globalTime, characterId.
// Feedback lines are single elements written by Anima, so a light attribute reader suffices.
export function readFeedback(line) {
  const kind = /^<\s*([A-Za-z]+)/.exec(line)?.[1] ?? '';
  const attr = (name) => new RegExp(`\\s${name}="([^"]*)"`).exec(line)?.[1];
  const time = Number(attr('globalTime'));
  return {
    kind,
    id: attr('id') ?? '',
    time_s: Number.isFinite(time) ? time : null,
    character: attr('characterId') ?? '',
    type: attr('type') ?? '',
  };
}

// The line as the log shows it: without the namespace attribute every element repeats.
export function shortenFeedback(line) {
  return line.replace(/\s+xmlns="[^"]*"/, '');
}
