"""Writes the development sets' audio: mono 16-bit WAV from float samples in -1..1 (numpy)."""
import wave

import numpy as np


def write_mono16(path, audio, rate):
    pcm = np.clip(np.round(np.asarray(audio) * 32767), -32768, 32767).astype('<i2')
    with wave.open(path, 'wb') as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(pcm.tobytes())
