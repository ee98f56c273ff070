// Types of web/isoz.mjs, the isoz WebAssembly decoder's JavaScript API.

/** What a decoded surface is made of, and how much of the stream it used. */
export interface SurfaceInfo {
  /** Bytes decoded (a sequence frame: its stream's length). */
  bytes: number;
  /** Octree level chunks decoded whole (of `levels`). */
  levelsComplete: number;
  levels: number;
  /** Vertices whose normal residual arrived (0 before the geometry chunks). */
  normalsDecoded: number;
  /** Every chunk decoded: the mesh is the stream's final, manifold surface. */
  complete: boolean;
  vertices: number;
  /** Polygons of the decoder's mesh (Dual Contouring quads mostly). */
  faces: number;
  /** Triangles in `indices` (the polygons split). */
  triangles: number;
  /** A stream decoder: the stream header has arrived (before it the surface is empty). */
  headerReceived: boolean;
}

/** A watertight surface in world coordinates, copied out of the WebAssembly heap. */
export interface Surface {
  /** x y z per vertex. */
  positions: Float32Array;
  /** Three vertex ids per triangle, counter-clockwise seen from outside. */
  indices: Uint32Array;
  /** Unit vertex normals (area-weighted from the triangles), x y z per vertex. */
  normals: Float32Array;
  info: SurfaceInfo;
}

export interface InitOptions {
  /** Where isoz_wasm.js and isoz_wasm.wasm are: a URL (browser) or a folder (Node). Default: ./build-wasm/web/. */
  dir?: string;
}

/** Decodes a stream while it arrives: any prefix gives a watertight surface. */
export interface StreamDecoder {
  /** Appends the next bytes (any chunking). */
  append(bytes: Uint8Array | ArrayBuffer): void;
  /** The surface of every byte so far; the same object until more bytes arrive. Throws the decoder's message on a corrupt stream. */
  current(): Surface;
  readonly bytesReceived: number;
  /** Frees the decoder's WebAssembly memory; the decoder is unusable afterwards. */
  delete(): void;
}

/** An .isozs sequence, parsed once. */
export interface SequenceDecoder {
  readonly frameCount: number;
  isKey(k: number): boolean;
  /** Frame k (decoding on from the frame before when it can). Throws the decoder's message. */
  frame(k: number): Surface;
  delete(): void;
}

/** Loads the WebAssembly module (once; every other call does it too). */
export function init(options?: InitOptions): Promise<unknown>;
export function createStreamDecoder(options?: InitOptions): Promise<StreamDecoder>;
/** The surface of a whole stream (a cut one rejects), or of its first maxBytes bytes. */
export function decode(bytes: Uint8Array | ArrayBuffer, options?: InitOptions & { maxBytes?: number }): Promise<Surface>;
export function createSequenceDecoder(bytes: Uint8Array | ArrayBuffer, options?: InitOptions): Promise<SequenceDecoder>;
/** Frame k of an .isozs sequence. */
export function decodeFrame(bytes: Uint8Array | ArrayBuffer, k: number, options?: InitOptions): Promise<Surface>;
/** Does the buffer start like an .isozs sequence? */
export function isSequence(bytes: Uint8Array): boolean;
/** FNV-1a (32 bits, hex) of the array's bytes: `isoz-decode info --checksums` prints the same for the positions. */
export function checksum(array: ArrayBufferView): string;
