-- penmime motion-set database (*.pmset.sqlite), schema version 1; later
-- versions add to it through the migrations beside it (migration_*.sql).
-- One file per motion set; the single source of truth for the editor and the
-- pipeline (DESIGN §4). The runtime never opens it: `penmime export` turns it
-- into a package. Opened with foreign_keys=ON and journal_mode=WAL; every
-- edit is one transaction.
--
-- Units: metres, seconds, degrees, DESIGN §2 world frame (+Y up, facing +Z).
-- Frames are 0-based indices into a clip.

-- Key/value facts about the file: schema_version (integer), name (the set's
-- name), created_by (tool version that created it).
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
) STRICT;

-- The set's skeleton, fixed by its first clip. Joints are listed parents
-- first (parent < idx); rest offsets are in metres in the parent's frame.
CREATE TABLE joint (
  idx      INTEGER PRIMARY KEY CHECK (idx >= 0),
  name     TEXT NOT NULL UNIQUE,
  parent   INTEGER CHECK (parent IS NULL OR parent < idx) REFERENCES joint(idx),
  offset_x REAL NOT NULL,
  offset_y REAL NOT NULL,
  offset_z REAL NOT NULL
) STRICT;

-- An imported clip, normalised to the world frame. `frames` holds, for each
-- frame and joint, 7 little-endian float32: rotation w x y z, translation x y z;
-- `scales` (NULL when unscaled) 3 float32 per frame and joint. A clip is
-- identified by the content hash of its source file and its name inside it,
-- so re-adding the same file changes nothing.
CREATE TABLE clip (
  id           INTEGER PRIMARY KEY,
  name         TEXT NOT NULL,
  source_path  TEXT NOT NULL,
  content_hash TEXT NOT NULL,          -- FNV-1a 64 of the source file, hex
  frame_time   REAL NOT NULL CHECK (frame_time > 0),
  frame_count  INTEGER NOT NULL CHECK (frame_count > 0),
  frames       BLOB NOT NULL,
  scales       BLOB,
  world_frame  TEXT NOT NULL,          -- JSON: units, axes and why, as `inspect` reports
  UNIQUE (content_hash, name)
) STRICT;

-- Foot contacts of a clip (first..last frame inclusive), from `set analyze`.
CREATE TABLE contact (
  clip_id     INTEGER NOT NULL REFERENCES clip(id) ON DELETE CASCADE,
  foot        TEXT NOT NULL CHECK (foot IN ('left', 'right')),
  first_frame INTEGER NOT NULL,
  last_frame  INTEGER NOT NULL CHECK (last_frame >= first_frame),
  PRIMARY KEY (clip_id, foot, first_frame)
) STRICT;

-- A module of DESIGN §4 (the paper's Table 2) present in the set.
CREATE TABLE module (
  id   INTEGER PRIMARY KEY,
  kind TEXT NOT NULL UNIQUE CHECK (kind IN ('locomotion', 'standing', 'jump', 'standing_jump',
        'turn_left', 'turn_right', 'step_left', 'step_right', 'step_back'))
) STRICT;

-- An example: a frame range of a clip assigned to a module. Ranges of one
-- clip within one module do not overlap (checked by the pipeline).
CREATE TABLE example (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE,
  module_id   INTEGER NOT NULL REFERENCES module(id) ON DELETE CASCADE,
  clip_id     INTEGER NOT NULL REFERENCES clip(id) ON DELETE CASCADE,
  first_frame INTEGER NOT NULL CHECK (first_frame >= 0),
  last_frame  INTEGER NOT NULL CHECK (last_frame > first_frame),
  mirrored    INTEGER NOT NULL DEFAULT 0 CHECK (mirrored IN (0, 1))
) STRICT;

-- The keyframes of an example, in order; `frame` is relative to the clip
-- (fractional frames allowed).
CREATE TABLE keyframe (
  example_id INTEGER NOT NULL REFERENCES example(id) ON DELETE CASCADE,
  idx        INTEGER NOT NULL CHECK (idx >= 0),
  frame      REAL NOT NULL,
  kind       TEXT NOT NULL CHECK (kind IN ('left_down', 'left_up', 'right_down', 'right_up',
              'takeoff', 'landing')),
  PRIMARY KEY (example_id, idx)
) STRICT;

-- Example parameters (DESIGN §4). A manual value wins over a computed one
-- and survives re-analysis.
CREATE TABLE parameter (
  example_id INTEGER NOT NULL REFERENCES example(id) ON DELETE CASCADE,
  name       TEXT NOT NULL CHECK (name IN ('speed', 'angle', 'tilt', 'bend_stretch', 'duck',
              'height')),
  value      REAL NOT NULL,
  source     TEXT NOT NULL CHECK (source IN ('computed', 'manual')),
  PRIMARY KEY (example_id, name)
) STRICT;

-- Pen interface configuration (DESIGN §7): gains, thresholds, filter alphas,
-- by the field names of penmime::InterfaceConfig. Missing keys take defaults.
CREATE TABLE config (
  key   TEXT PRIMARY KEY,
  value REAL NOT NULL
) STRICT;
