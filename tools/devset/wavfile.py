"""The development sets' audio: mono 16-bit WAV to and from float samples in -1..1 (numpy)."""
import wave

import numpy as np


def write_mono16(path, audio, rate):
    pcm = np.clip(np.round(np.asarray(audio) * 32767), -32768, 32767).astype('<i2')
    with wave.open(path, 'wb') as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(pcm.tobytes())


def read_mono(path):
    """(samples, rate) of a 16-bit WAV file, its channels averaged."""
    with wave.open(path, 'rb') as w:
        assert w.getsampwidth() == 2, f'{path}: 16-bit PCM expected'
        rate, channels = w.getframerate(), w.getnchannels()
        pcm = np.frombuffer(w.readframes(w.getnframes()), dtype='<i2').astype(np.float32) / 32768
    return pcm.reshape(-1, channels).mean(axis=1), rate
