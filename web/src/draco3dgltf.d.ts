// draco3dgltf ships no types; the worker only calls its decoder factory (web/src/decoders.ts).
declare module 'draco3dgltf/draco_decoder_gltf_nodejs.js' {
  const createDecoderModule: (options?: object) => Promise<object>;
  export default createDecoderModule;
}
