#!/usr/bin/env bash
# Writes the bad inputs of the catalogue (docs/reliability.md) into DIR: hostile YAML, broken plugins, damaged
# models, images and datasets. Nothing here is checked in as a binary: every file is made from a recipe, and the
# models are damaged copies of one trained here on a few synthetic scenes.
#   tests/bad_inputs/make_inputs.sh DIR GESTUREFLOW SOURCE_DIR BROKEN_PLUGIN_DIR
set -euo pipefail
DIR=$1 GF=$2 SRC=$3 BROKEN=$4
mkdir -p "$DIR" && cd "$DIR"
ln -sfn "$SRC/pipelines" pipelines

# --- YAML --------------------------------------------------------------------------------------------------
SOURCE='  - {id: s, type: SyntheticSource, params: {count: 3}, outputs: {FRAME: f}}'
printf 'nodes:\n  - id: a\n\ttype: SyntheticSource\n' > tab.yaml
printf 'nodes:\n  - id: a\n    id: b\n    type: SyntheticSource\n    outputs: {FRAME: f}\n' > dupkey.yaml
printf 'nodes:\n%s\nnodes: []\n' "$SOURCE" > dupkey_top.yaml
python3 - <<'EOF'
s = 'defs:\n  x0: &a0 [1,1,1,1,1,1,1,1,1,1]\n'
for i in range(1, 7):
    s += '  x%d: &a%d [%s]\n' % (i, i, ','.join(['*a%d' % (i - 1)] * 10))
s += 'nodes:\n  - {id: s, type: SynthSource, params: {classes: *a6}, outputs: {FRAME: f}}\n'
open('alias_bomb.yaml', 'w').write(s)
open('deep.yaml', 'w').write('nodes:\n  - {id: s, type: SyntheticSource, params: {count: ' + '[' * 100 + '1' + ']' * 100 + '}, outputs: {FRAME: f}}\n')
open('deeper.yaml', 'w').write('nodes: ' + '[' * 100000 + ']' * 100000 + '\n')
open('nonutf8.yaml', 'wb').write(b'nodes:\n  - {id: \xff\xfe, type: SyntheticSource, outputs: {FRAME: f}}\n')
open('binary.yaml', 'wb').write(bytes(range(256)) * 20)
open('nul.yaml', 'wb').write(b'nodes:\n  - {id: s\x00, type: SyntheticSource, outputs: {FRAME: f}}\n')
open('big.yaml', 'w').write('nodes: []\n' + ('#' * 100 + '\n') * 60000)
open('list.yaml', 'w').write('- nodes\n- []\n')
EOF
printf 'nodes:\n  - {id: s, type: SyntheticSource, params: {count: 1e400}, outputs: {FRAME: f}}\n' > huge_number.yaml
printf 'nodes:\n  - {id: s, type: SyntheticSource, params: {count: 99999999999999999999999}, outputs: {FRAME: f}}\n' > huge_int.yaml
printf 'nodes:\n  - {id: s, type: SyntheticSource, params: {count: [1, 2]}, outputs: {FRAME: f}}\n' > wrong_type.yaml
printf 'nodes:\n  - {id: s, type: SyntheticSource, params: {fps: .nan}, outputs: {FRAME: f}}\n' > nan_param.yaml
: > empty.yaml
printf 'include: [loop_b.yaml]\nnodes:\n%s\n' "$SOURCE" > loop_a.yaml
printf 'include: [loop_a.yaml]\nnodes: []\n' > loop_b.yaml
printf 'include: [/dev/zero]\nnodes:\n%s\n' "$SOURCE" > include_dev_zero.yaml
mkfifo include.fifo 2>/dev/null || true
printf 'include: [include.fifo]\nnodes:\n%s\n' "$SOURCE" > include_fifo.yaml
printf 'name: ../../evil\nnodes:\n%s\n' "$SOURCE" > name_path.yaml
printf 'name: /tmp/evil\nnodes:\n%s\n' "$SOURCE" > name_absolute.yaml
printf 'nodes:\n%s\n  - {id: a, type: ResultsWriter, params: {path: out/r.jsonl}, inputs: {FRAME: f}}\n  - {id: b, type: ResultsWriter, params: {path: out/./r.jsonl}, inputs: {FRAME: f}}\n' "$SOURCE" > two_writers.yaml
printf 'nodes:\n%s\n  - {id: r, type: ResultsWriter, params: {path: afile/r.jsonl}, inputs: {FRAME: f}}\n' "$SOURCE" > out_under_file.yaml
printf 'nodes:\n%s\n  - {id: r, type: ResultsWriter, params: {path: /dev/full}, inputs: {FRAME: f}}\n' "$SOURCE" > disk_full.yaml
echo "a file, not a folder" > afile

# --- Plugins -----------------------------------------------------------------------------------------------
mkdir -p plugins_notelf plugins_fifo plugins_noentry plugins_abi plugins_throws
echo "not a shared library" > plugins_notelf/gf_text.so
mkfifo plugins_fifo/gf_fifo.so 2>/dev/null || true
cp "$BROKEN"/no_entry/*.so plugins_noentry/
cp "$BROKEN"/wrong_abi/*.so plugins_abi/
cp "$BROKEN"/throws/*.so plugins_throws/
mkdir -p plugins_crash && cp "$BROKEN"/crashes/*.so plugins_crash/
printf 'nodes:\n  - {id: s, type: SyntheticSource, params: {count: 5}, outputs: {FRAME: f}}\n  - {id: boom, type: CrashingNode, inputs: {FRAME: f}, outputs: {FRAME: g}}\n' > crash.yaml

# --- Models: a real one, then damaged copies ----------------------------------------------------------------
"$GF" -q synth --out train --per-class 8 --persons 4 --width 320 --height 240 --difficulty easy --seed 3 >/dev/null
"$GF" -q train pipelines/p1_svm.yaml --dataset train/manifest.csv --split all --no-evaluate --opt grid=coarse \
  --out good_svm.model >/dev/null
python3 - <<'EOF'
import re
good = open('good_svm.model').read()
open('truncated_svm.model', 'w').write(good[: len(good) // 2])
open('version_svm.model', 'w').write(re.sub(r'gestureflow_model: \d+', 'gestureflow_model: 99', good, count=1))
open('layout_svm.model', 'w').write(re.sub(r'(features: \[)[^,\]]+', r'\1not_a_feature', good, count=1))
open('nan_gamma_svm.model', 'w').write(re.sub(r'(?m)^(  gamma: ).*$', r'\1.nan', good, count=1))
open('huge_scale_svm.model', 'w').write(good.replace('    lower: -1\n', '    lower: -1e308\n', 1))
open('total_sv_svm.model', 'w').write(re.sub(r'total_sv \d+', 'total_sv 2000000000', good, count=1))
# The libsvm text sits in a YAML string with its line breaks written as \n.
open('no_rho_svm.model', 'w').write(re.sub(r'rho [^\\]*\\n', '', good, count=1))
open('nan_sv_svm.model', 'w').write(re.sub(r'(SV\\n)([^ ]+) ', r'\1nan ', good, count=1))
open('garbage_svm.model', 'w').write('\x00\x01\x02 not a model at all\n')
# Found by fuzzing (tools/fuzz.sh model): NUL bytes inside a number of the libsvm text (libsvm leaked on it).
open('nul_svm.model', 'w').write(re.sub(r'(probA [^ ]+)', '\\1\\\\0\\\\0\\\\0', good, count=1))
EOF
# A pipeline that loads a model given on the command line (--set svm.model=FILE), on 3 synthetic frames.
# HandLandmarks' network file (a TFLite FlatBuffer): one that is not, and one cut short.
printf 'name: landmark_check\nnodes:\n  - {id: camera, type: SynthSource, params: {count: 2}, outputs: {FRAME: frames}}\n  - {id: lm, type: HandLandmarks, params: {crop: frame, model: no_such.tflite}, inputs: {FRAME: frames}, outputs: {FEATURES: f}}\n' > landmark_check.yaml
printf 'TFL3 but not at byte 4' > text.tflite
printf '\x20\x00\x00\x00TFL3\x00\x00\x00\x00' > cut.tflite
printf 'name: model_check\ninclude: [pipelines/include/p1_core.yaml]\nnodes:\n  - {id: camera, type: SynthSource, params: {count: 3}, outputs: {FRAME: frames}}\n  - {id: svm, type: SvmClassifier, params: {model: good_svm.model}, inputs: {FEATURES: p1.features}, outputs: {GESTURE: g}}\n' > model_check.yaml

# --- Images and datasets ------------------------------------------------------------------------------------
python3 - <<'EOF'
import os, struct, zlib
def png(w, h, depth=8, color=2, rows=None):
    def chunk(t, d):
        return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    ch = {0: 1, 2: 3, 4: 2, 6: 4}[color] * depth // 8
    raw = rows if rows is not None else b''.join(b'\x00' + bytes([200]) * (w * ch) for _ in range(h))
    return b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, depth, color, 0, 0, 0)) + \
        chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')
def put(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    open(path, 'wb').write(data)
good = open('train/1/' + sorted(f for f in os.listdir('train/1') if f.endswith('.png') and not f.endswith('.mask.png'))[0], 'rb').read()
# ds: one good image per class plus the damaged ones, in class 1
for c in ['1', '2']:
    put('ds/%s/good.png' % c, open('train/%s/%s' % (c, sorted(x for x in os.listdir('train/' + c) if x.endswith('.png') and not x.endswith('.mask.png'))[0]), 'rb').read())
put('ds/1/truncated.png', good[: len(good) // 3])
put('ds/1/random.png', os.urandom(4000))
put('ds/1/zero.png', b'')
# 30000 x 30000, declared in the header; the data is a few KB (one zero row repeated: a decompression bomb)
put('ds/1/bomb.png', png(30000, 30000, rows=b'\x00' * 10))
put('ds/1/one_pixel.png', png(1, 1))
put('ds/1/sixteen_bit.png', png(64, 48, depth=16))
put('ds/1/grey.png', png(64, 48, color=0))
# Found by fuzzing (tools/fuzz.sh image_decode): "DICM" at offset 128 sent this to OpenCV's DICOM decoder, which
# aborted the process. Now only PNG, JPEG, BMP, TIFF, WebP and PNM files reach a decoder.
put('ds/1/dicom.png', bytes.fromhex('ff' + '16' * 73 + 'd8ffffffc0867d00206100005252525252525252525252525252525252525252'
                                    '0100525252525252ffffffffffd8ffffd8ffffd4ffff4449434dd8'))
put('ds/1/rgba.png', png(64, 48, color=6))
put('ds/1/caf\xe9.png'.encode('latin-1'), good)  # a file name that is not UTF-8
put('ds_empty_class/1/good.png', good)
os.makedirs('ds_empty_class/2', exist_ok=True)
os.makedirs('ds_no_classes', exist_ok=True)
open('manifest_bad_row.csv', 'w').write('path,label\nds/1/good.png,1\nds/2/good.png\n')
open('manifest_escape.csv', 'w').write('path,label\nds/1/good.png,1\n../../../../etc/passwd,2\n')
# Found by fuzzing (tools/fuzz.sh manifest): a YAML manifest whose label is a map ended the process.
open('manifest_map_label.yaml', 'w').write('- {path: ds/1/good.png, label: 1}\n- {path: ds/2/good.png, label: {two: 2}}\n')
open('video_random.avi', 'wb').write(os.urandom(20000))
open('bag_truncated.bag', 'wb').write(b'#ROSBAG V2.0\n' + os.urandom(100))
EOF
ln -sfn loop.png ds/2/loop.png  # a link to itself: ELOOP
# one class only, for the template trainer
mkdir -p one_class/1 && cp ds/1/good.png one_class/1/
