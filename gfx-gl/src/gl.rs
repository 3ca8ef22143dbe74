//! `glfx_gl::gl` with the `counting` feature: the `gl` crate, with every function glfx calls
//! wrapped to count calls and bytes uploaded (see [`crate::counters`]). Without the feature
//! `glfx_gl::gl` is the `gl` crate itself. The wrapped list is the set of functions the
//! workspace calls; any other `gl` function passes through uncounted.
#![allow(non_snake_case, clippy::too_many_arguments, clippy::missing_safety_doc)]

pub use ::gl::*;

/// Bytes a `glTexSubImage2D` of `width` x `height` in `format`/`type_` reads from the client.
fn pixel_bytes(width: ::gl::types::GLsizei, height: ::gl::types::GLsizei, format: u32, type_: u32) -> u64 {
    let channels = match format {
        ::gl::RED | ::gl::DEPTH_COMPONENT => 1,
        ::gl::RG => 2,
        ::gl::RGB => 3,
        _ => 4,
    };
    let size = match type_ {
        ::gl::UNSIGNED_BYTE | ::gl::BYTE => 1,
        ::gl::HALF_FLOAT | ::gl::UNSIGNED_SHORT | ::gl::SHORT => 2,
        _ => 4,
    };
    width.max(0) as u64 * height.max(0) as u64 * channels * size
}

macro_rules! counted {
    ($(($name:ident, ($($arg:ident : $ty:ty),*), $ret:ty, [$($a:ident),*], $bytes:expr);)*) => {
        $(
            #[doc = concat!("`gl", stringify!($name), "`, counted (calls and uploaded bytes).")]
            #[inline]
            pub unsafe fn $name($($arg: $ty),*) -> $ret {
                crate::counters::add($bytes);
                unsafe { ::gl::$name($($a),*) }
            }
        )*
    };
}

counted! {
    (ActiveTexture, (texture: ::gl::types::GLenum), (), [texture], 0);
    (AttachShader, (program: ::gl::types::GLuint, shader: ::gl::types::GLuint), (), [program, shader], 0);
    (BeginQuery, (target: ::gl::types::GLenum, id: ::gl::types::GLuint), (), [target, id], 0);
    (BindBuffer, (target: ::gl::types::GLenum, buffer: ::gl::types::GLuint), (), [target, buffer], 0);
    (BindBufferBase, (target: ::gl::types::GLenum, index: ::gl::types::GLuint, buffer: ::gl::types::GLuint), (), [target, index, buffer], 0);
    (BindBufferRange, (target: ::gl::types::GLenum, index: ::gl::types::GLuint, buffer: ::gl::types::GLuint, offset: ::gl::types::GLintptr, size: ::gl::types::GLsizeiptr), (), [target, index, buffer, offset, size], 0);
    (BindFramebuffer, (target: ::gl::types::GLenum, framebuffer: ::gl::types::GLuint), (), [target, framebuffer], 0);
    (BindSampler, (unit: ::gl::types::GLuint, sampler: ::gl::types::GLuint), (), [unit, sampler], 0);
    (BindTexture, (target: ::gl::types::GLenum, texture: ::gl::types::GLuint), (), [target, texture], 0);
    (BindTextureUnit, (unit: ::gl::types::GLuint, texture: ::gl::types::GLuint), (), [unit, texture], 0);
    (BindVertexArray, (array: ::gl::types::GLuint), (), [array], 0);
    (BlendColor, (red: ::gl::types::GLfloat, green: ::gl::types::GLfloat, blue: ::gl::types::GLfloat, alpha: ::gl::types::GLfloat), (), [red, green, blue, alpha], 0);
    (BlendEquation, (mode: ::gl::types::GLenum), (), [mode], 0);
    (BlendEquationSeparate, (modeRGB: ::gl::types::GLenum, modeAlpha: ::gl::types::GLenum), (), [modeRGB, modeAlpha], 0);
    (BlendFunc, (sfactor: ::gl::types::GLenum, dfactor: ::gl::types::GLenum), (), [sfactor, dfactor], 0);
    (BlendFuncSeparate, (sfactorRGB: ::gl::types::GLenum, dfactorRGB: ::gl::types::GLenum, sfactorAlpha: ::gl::types::GLenum, dfactorAlpha: ::gl::types::GLenum), (), [sfactorRGB, dfactorRGB, sfactorAlpha, dfactorAlpha], 0);
    (BlitFramebuffer, (srcX0: ::gl::types::GLint, srcY0: ::gl::types::GLint, srcX1: ::gl::types::GLint, srcY1: ::gl::types::GLint, dstX0: ::gl::types::GLint, dstY0: ::gl::types::GLint, dstX1: ::gl::types::GLint, dstY1: ::gl::types::GLint, mask: ::gl::types::GLbitfield, filter: ::gl::types::GLenum), (), [srcX0, srcY0, srcX1, srcY1, dstX0, dstY0, dstX1, dstY1, mask, filter], 0);
    (BufferData, (target: ::gl::types::GLenum, size: ::gl::types::GLsizeiptr, data: *const std::os::raw::c_void, usage: ::gl::types::GLenum), (), [target, size, data, usage], if data.is_null() { 0 } else { size.max(0) as u64 });
    (BufferStorage, (target: ::gl::types::GLenum, size: ::gl::types::GLsizeiptr, data: *const std::os::raw::c_void, flags: ::gl::types::GLbitfield), (), [target, size, data, flags], 0);
    (BufferSubData, (target: ::gl::types::GLenum, offset: ::gl::types::GLintptr, size: ::gl::types::GLsizeiptr, data: *const std::os::raw::c_void), (), [target, offset, size, data], if data.is_null() { 0 } else { size.max(0) as u64 });
    (CheckFramebufferStatus, (target: ::gl::types::GLenum), ::gl::types::GLenum, [target], 0);
    (Clear, (mask: ::gl::types::GLbitfield), (), [mask], 0);
    (ClearBufferData, (target: ::gl::types::GLenum, internalformat: ::gl::types::GLenum, format: ::gl::types::GLenum, type_: ::gl::types::GLenum, data: *const std::os::raw::c_void), (), [target, internalformat, format, type_, data], 0);
    (ClearColor, (red: ::gl::types::GLfloat, green: ::gl::types::GLfloat, blue: ::gl::types::GLfloat, alpha: ::gl::types::GLfloat), (), [red, green, blue, alpha], 0);
    (ClearDepth, (depth: ::gl::types::GLdouble), (), [depth], 0);
    (ClipControl, (origin: ::gl::types::GLenum, depth: ::gl::types::GLenum), (), [origin, depth], 0);
    (ColorMask, (red: ::gl::types::GLboolean, green: ::gl::types::GLboolean, blue: ::gl::types::GLboolean, alpha: ::gl::types::GLboolean), (), [red, green, blue, alpha], 0);
    (CompileShader, (shader: ::gl::types::GLuint), (), [shader], 0);
    (CreateBuffers, (n: ::gl::types::GLsizei, buffers: *mut ::gl::types::GLuint), (), [n, buffers], 0);
    (CreateProgram, (), ::gl::types::GLuint, [], 0);
    (CreateShader, (type_: ::gl::types::GLenum), ::gl::types::GLuint, [type_], 0);
    (CullFace, (mode: ::gl::types::GLenum), (), [mode], 0);
    (DebugMessageCallback, (callback: ::gl::types::GLDEBUGPROC, userParam: *const std::os::raw::c_void), (), [callback, userParam], 0);
    (DebugMessageControl, (source: ::gl::types::GLenum, type_: ::gl::types::GLenum, severity: ::gl::types::GLenum, count: ::gl::types::GLsizei, ids: *const ::gl::types::GLuint, enabled: ::gl::types::GLboolean), (), [source, type_, severity, count, ids, enabled], 0);
    (DeleteBuffers, (n: ::gl::types::GLsizei, buffers: *const ::gl::types::GLuint), (), [n, buffers], 0);
    (DeleteFramebuffers, (n: ::gl::types::GLsizei, framebuffers: *const ::gl::types::GLuint), (), [n, framebuffers], 0);
    (DeleteProgram, (program: ::gl::types::GLuint), (), [program], 0);
    (DeleteQueries, (n: ::gl::types::GLsizei, ids: *const ::gl::types::GLuint), (), [n, ids], 0);
    (DeleteSamplers, (count: ::gl::types::GLsizei, samplers: *const ::gl::types::GLuint), (), [count, samplers], 0);
    (DeleteShader, (shader: ::gl::types::GLuint), (), [shader], 0);
    (DeleteTextures, (n: ::gl::types::GLsizei, textures: *const ::gl::types::GLuint), (), [n, textures], 0);
    (DeleteVertexArrays, (n: ::gl::types::GLsizei, arrays: *const ::gl::types::GLuint), (), [n, arrays], 0);
    (DepthFunc, (func: ::gl::types::GLenum), (), [func], 0);
    (DepthMask, (flag: ::gl::types::GLboolean), (), [flag], 0);
    (DetachShader, (program: ::gl::types::GLuint, shader: ::gl::types::GLuint), (), [program, shader], 0);
    (Disable, (cap: ::gl::types::GLenum), (), [cap], 0);
    (DispatchCompute, (num_groups_x: ::gl::types::GLuint, num_groups_y: ::gl::types::GLuint, num_groups_z: ::gl::types::GLuint), (), [num_groups_x, num_groups_y, num_groups_z], 0);
    (DrawArrays, (mode: ::gl::types::GLenum, first: ::gl::types::GLint, count: ::gl::types::GLsizei), (), [mode, first, count], 0);
    (DrawArraysInstanced, (mode: ::gl::types::GLenum, first: ::gl::types::GLint, count: ::gl::types::GLsizei, instancecount: ::gl::types::GLsizei), (), [mode, first, count, instancecount], 0);
    (DrawBuffer, (buf: ::gl::types::GLenum), (), [buf], 0);
    (DrawBuffers, (n: ::gl::types::GLsizei, bufs: *const ::gl::types::GLenum), (), [n, bufs], 0);
    (DrawElementsBaseVertex, (mode: ::gl::types::GLenum, count: ::gl::types::GLsizei, type_: ::gl::types::GLenum, indices: *const std::os::raw::c_void, basevertex: ::gl::types::GLint), (), [mode, count, type_, indices, basevertex], 0);
    (DrawElementsInstanced, (mode: ::gl::types::GLenum, count: ::gl::types::GLsizei, type_: ::gl::types::GLenum, indices: *const std::os::raw::c_void, instancecount: ::gl::types::GLsizei), (), [mode, count, type_, indices, instancecount], 0);
    (DrawElementsInstancedBaseInstance, (mode: ::gl::types::GLenum, count: ::gl::types::GLsizei, type_: ::gl::types::GLenum, indices: *const std::os::raw::c_void, instancecount: ::gl::types::GLsizei, baseinstance: ::gl::types::GLuint), (), [mode, count, type_, indices, instancecount, baseinstance], 0);
    (Enable, (cap: ::gl::types::GLenum), (), [cap], 0);
    (EnableVertexAttribArray, (index: ::gl::types::GLuint), (), [index], 0);
    (EndQuery, (target: ::gl::types::GLenum), (), [target], 0);
    (Finish, (), (), [], 0);
    (FramebufferTexture2D, (target: ::gl::types::GLenum, attachment: ::gl::types::GLenum, textarget: ::gl::types::GLenum, texture: ::gl::types::GLuint, level: ::gl::types::GLint), (), [target, attachment, textarget, texture, level], 0);
    (FrontFace, (mode: ::gl::types::GLenum), (), [mode], 0);
    (GenBuffers, (n: ::gl::types::GLsizei, buffers: *mut ::gl::types::GLuint), (), [n, buffers], 0);
    (GenFramebuffers, (n: ::gl::types::GLsizei, framebuffers: *mut ::gl::types::GLuint), (), [n, framebuffers], 0);
    (GenQueries, (n: ::gl::types::GLsizei, ids: *mut ::gl::types::GLuint), (), [n, ids], 0);
    (GenSamplers, (count: ::gl::types::GLsizei, samplers: *mut ::gl::types::GLuint), (), [count, samplers], 0);
    (GenTextures, (n: ::gl::types::GLsizei, textures: *mut ::gl::types::GLuint), (), [n, textures], 0);
    (GenVertexArrays, (n: ::gl::types::GLsizei, arrays: *mut ::gl::types::GLuint), (), [n, arrays], 0);
    (GenerateMipmap, (target: ::gl::types::GLenum), (), [target], 0);
    (GetBooleanv, (pname: ::gl::types::GLenum, data: *mut ::gl::types::GLboolean), (), [pname, data], 0);
    (GetError, (), ::gl::types::GLenum, [], 0);
    (GetBufferSubData, (target: ::gl::types::GLenum, offset: ::gl::types::GLintptr, size: ::gl::types::GLsizeiptr, data: *mut std::os::raw::c_void), (), [target, offset, size, data], 0);
    (GetFloatv, (pname: ::gl::types::GLenum, data: *mut ::gl::types::GLfloat), (), [pname, data], 0);
    (GetIntegeri_v, (target: ::gl::types::GLenum, index: ::gl::types::GLuint, data: *mut ::gl::types::GLint), (), [target, index, data], 0);
    (GetIntegerv, (pname: ::gl::types::GLenum, data: *mut ::gl::types::GLint), (), [pname, data], 0);
    (GetProgramInfoLog, (program: ::gl::types::GLuint, bufSize: ::gl::types::GLsizei, length: *mut ::gl::types::GLsizei, infoLog: *mut ::gl::types::GLchar), (), [program, bufSize, length, infoLog], 0);
    (GetProgramiv, (program: ::gl::types::GLuint, pname: ::gl::types::GLenum, params: *mut ::gl::types::GLint), (), [program, pname, params], 0);
    (GetQueryObjectiv, (id: ::gl::types::GLuint, pname: ::gl::types::GLenum, params: *mut ::gl::types::GLint), (), [id, pname, params], 0);
    (GetQueryObjectui64v, (id: ::gl::types::GLuint, pname: ::gl::types::GLenum, params: *mut ::gl::types::GLuint64), (), [id, pname, params], 0);
    (GetShaderInfoLog, (shader: ::gl::types::GLuint, bufSize: ::gl::types::GLsizei, length: *mut ::gl::types::GLsizei, infoLog: *mut ::gl::types::GLchar), (), [shader, bufSize, length, infoLog], 0);
    (GetShaderiv, (shader: ::gl::types::GLuint, pname: ::gl::types::GLenum, params: *mut ::gl::types::GLint), (), [shader, pname, params], 0);
    (GetString, (name: ::gl::types::GLenum), *const ::gl::types::GLubyte, [name], 0);
    (GetTexImage, (target: ::gl::types::GLenum, level: ::gl::types::GLint, format: ::gl::types::GLenum, type_: ::gl::types::GLenum, pixels: *mut std::os::raw::c_void), (), [target, level, format, type_, pixels], 0);
    (GetTexLevelParameteriv, (target: ::gl::types::GLenum, level: ::gl::types::GLint, pname: ::gl::types::GLenum, params: *mut ::gl::types::GLint), (), [target, level, pname, params], 0);
    (GetUniformLocation, (program: ::gl::types::GLuint, name: *const ::gl::types::GLchar), ::gl::types::GLint, [program, name], 0);
    (GetnUniformfv, (program: ::gl::types::GLuint, location: ::gl::types::GLint, bufSize: ::gl::types::GLsizei, params: *mut ::gl::types::GLfloat), (), [program, location, bufSize, params], 0);
    (IsBuffer, (buffer: ::gl::types::GLuint), ::gl::types::GLboolean, [buffer], 0);
    (IsEnabled, (cap: ::gl::types::GLenum), ::gl::types::GLboolean, [cap], 0);
    (IsFramebuffer, (framebuffer: ::gl::types::GLuint), ::gl::types::GLboolean, [framebuffer], 0);
    (IsTexture, (texture: ::gl::types::GLuint), ::gl::types::GLboolean, [texture], 0);
    (LineWidth, (width: ::gl::types::GLfloat), (), [width], 0);
    (LinkProgram, (program: ::gl::types::GLuint), (), [program], 0);
    (MemoryBarrier, (barriers: ::gl::types::GLbitfield), (), [barriers], 0);
    (MultiDrawElementsIndirect, (mode: ::gl::types::GLenum, type_: ::gl::types::GLenum, indirect: *const std::os::raw::c_void, drawcount: ::gl::types::GLsizei, stride: ::gl::types::GLsizei), (), [mode, type_, indirect, drawcount, stride], 0);
    (NamedBufferData, (buffer: ::gl::types::GLuint, size: ::gl::types::GLsizeiptr, data: *const std::os::raw::c_void, usage: ::gl::types::GLenum), (), [buffer, size, data, usage], 0);
    (ObjectLabel, (identifier: ::gl::types::GLenum, name: ::gl::types::GLuint, length: ::gl::types::GLsizei, label: *const ::gl::types::GLchar), (), [identifier, name, length, label], 0);
    (PixelStorei, (pname: ::gl::types::GLenum, param: ::gl::types::GLint), (), [pname, param], 0);
    (PointParameteri, (pname: ::gl::types::GLenum, param: ::gl::types::GLint), (), [pname, param], 0);
    (PolygonMode, (face: ::gl::types::GLenum, mode: ::gl::types::GLenum), (), [face, mode], 0);
    (PolygonOffset, (factor: ::gl::types::GLfloat, units: ::gl::types::GLfloat), (), [factor, units], 0);
    (PopDebugGroup, (), (), [], 0);
    (PushDebugGroup, (source: ::gl::types::GLenum, id: ::gl::types::GLuint, length: ::gl::types::GLsizei, message: *const ::gl::types::GLchar), (), [source, id, length, message], 0);
    (QueryCounter, (id: ::gl::types::GLuint, target: ::gl::types::GLenum), (), [id, target], 0);
    (ReadBuffer, (src: ::gl::types::GLenum), (), [src], 0);
    (ReadPixels, (x: ::gl::types::GLint, y: ::gl::types::GLint, width: ::gl::types::GLsizei, height: ::gl::types::GLsizei, format: ::gl::types::GLenum, type_: ::gl::types::GLenum, pixels: *mut std::os::raw::c_void), (), [x, y, width, height, format, type_, pixels], 0);
    (SamplerParameteri, (sampler: ::gl::types::GLuint, pname: ::gl::types::GLenum, param: ::gl::types::GLint), (), [sampler, pname, param], 0);
    (Scissor, (x: ::gl::types::GLint, y: ::gl::types::GLint, width: ::gl::types::GLsizei, height: ::gl::types::GLsizei), (), [x, y, width, height], 0);
    (ShaderSource, (shader: ::gl::types::GLuint, count: ::gl::types::GLsizei, string: *const *const ::gl::types::GLchar, length: *const ::gl::types::GLint), (), [shader, count, string, length], 0);
    (StencilFunc, (func: ::gl::types::GLenum, ref_: ::gl::types::GLint, mask: ::gl::types::GLuint), (), [func, ref_, mask], 0);
    (StencilMask, (mask: ::gl::types::GLuint), (), [mask], 0);
    (TexImage2D, (target: ::gl::types::GLenum, level: ::gl::types::GLint, internalformat: ::gl::types::GLint, width: ::gl::types::GLsizei, height: ::gl::types::GLsizei, border: ::gl::types::GLint, format: ::gl::types::GLenum, type_: ::gl::types::GLenum, pixels: *const std::os::raw::c_void), (), [target, level, internalformat, width, height, border, format, type_, pixels], 0);
    (TexParameterfv, (target: ::gl::types::GLenum, pname: ::gl::types::GLenum, params: *const ::gl::types::GLfloat), (), [target, pname, params], 0);
    (TexParameteri, (target: ::gl::types::GLenum, pname: ::gl::types::GLenum, param: ::gl::types::GLint), (), [target, pname, param], 0);
    (TexStorage2D, (target: ::gl::types::GLenum, levels: ::gl::types::GLsizei, internalformat: ::gl::types::GLenum, width: ::gl::types::GLsizei, height: ::gl::types::GLsizei), (), [target, levels, internalformat, width, height], 0);
    (TexSubImage2D, (target: ::gl::types::GLenum, level: ::gl::types::GLint, xoffset: ::gl::types::GLint, yoffset: ::gl::types::GLint, width: ::gl::types::GLsizei, height: ::gl::types::GLsizei, format: ::gl::types::GLenum, type_: ::gl::types::GLenum, pixels: *const std::os::raw::c_void), (), [target, level, xoffset, yoffset, width, height, format, type_, pixels], pixel_bytes(width, height, format, type_));
    (TextureBarrier, (), (), [], 0);
    (TextureStorage2D, (texture: ::gl::types::GLuint, levels: ::gl::types::GLsizei, internalformat: ::gl::types::GLenum, width: ::gl::types::GLsizei, height: ::gl::types::GLsizei), (), [texture, levels, internalformat, width, height], 0);
    (TextureView, (texture: ::gl::types::GLuint, target: ::gl::types::GLenum, origtexture: ::gl::types::GLuint, internalformat: ::gl::types::GLenum, minlevel: ::gl::types::GLuint, numlevels: ::gl::types::GLuint, minlayer: ::gl::types::GLuint, numlayers: ::gl::types::GLuint), (), [texture, target, origtexture, internalformat, minlevel, numlevels, minlayer, numlayers], 0);
    (Uniform1f, (location: ::gl::types::GLint, v0: ::gl::types::GLfloat), (), [location, v0], 4);
    (Uniform1fv, (location: ::gl::types::GLint, count: ::gl::types::GLsizei, value: *const ::gl::types::GLfloat), (), [location, count, value], 4 * count as u64);
    (Uniform1i, (location: ::gl::types::GLint, v0: ::gl::types::GLint), (), [location, v0], 4);
    (Uniform1ui, (location: ::gl::types::GLint, v0: ::gl::types::GLuint), (), [location, v0], 4);
    (Uniform2f, (location: ::gl::types::GLint, v0: ::gl::types::GLfloat, v1: ::gl::types::GLfloat), (), [location, v0, v1], 8);
    (Uniform3f, (location: ::gl::types::GLint, v0: ::gl::types::GLfloat, v1: ::gl::types::GLfloat, v2: ::gl::types::GLfloat), (), [location, v0, v1, v2], 12);
    (Uniform4f, (location: ::gl::types::GLint, v0: ::gl::types::GLfloat, v1: ::gl::types::GLfloat, v2: ::gl::types::GLfloat, v3: ::gl::types::GLfloat), (), [location, v0, v1, v2, v3], 16);
    (Uniform4fv, (location: ::gl::types::GLint, count: ::gl::types::GLsizei, value: *const ::gl::types::GLfloat), (), [location, count, value], 16 * count as u64);
    (UniformMatrix2fv, (location: ::gl::types::GLint, count: ::gl::types::GLsizei, transpose: ::gl::types::GLboolean, value: *const ::gl::types::GLfloat), (), [location, count, transpose, value], 16 * count as u64);
    (UniformMatrix4fv, (location: ::gl::types::GLint, count: ::gl::types::GLsizei, transpose: ::gl::types::GLboolean, value: *const ::gl::types::GLfloat), (), [location, count, transpose, value], 64 * count as u64);
    (UseProgram, (program: ::gl::types::GLuint), (), [program], 0);
    (VertexArrayAttribBinding, (vaobj: ::gl::types::GLuint, attribindex: ::gl::types::GLuint, bindingindex: ::gl::types::GLuint), (), [vaobj, attribindex, bindingindex], 0);
    (VertexAttribBinding, (attribindex: ::gl::types::GLuint, bindingindex: ::gl::types::GLuint), (), [attribindex, bindingindex], 0);
    (VertexAttribDivisor, (index: ::gl::types::GLuint, divisor: ::gl::types::GLuint), (), [index, divisor], 0);
    (VertexAttribIPointer, (index: ::gl::types::GLuint, size: ::gl::types::GLint, type_: ::gl::types::GLenum, stride: ::gl::types::GLsizei, pointer: *const std::os::raw::c_void), (), [index, size, type_, stride, pointer], 0);
    (VertexAttribPointer, (index: ::gl::types::GLuint, size: ::gl::types::GLint, type_: ::gl::types::GLenum, normalized: ::gl::types::GLboolean, stride: ::gl::types::GLsizei, pointer: *const std::os::raw::c_void), (), [index, size, type_, normalized, stride, pointer], 0);
    (Viewport, (x: ::gl::types::GLint, y: ::gl::types::GLint, width: ::gl::types::GLsizei, height: ::gl::types::GLsizei), (), [x, y, width, height], 0);
}
