//! The viewer's window (minifb): key codes into the viewer's [`Key`]s, the mouse and wheel into
//! [`Input`]s, and the viewer's pictures onto the screen. Everything else is library code
//! (`terrell::drivers::view`), tested without a display.

use minifb::{InputCallback, Key as K, MouseButton, MouseMode, Window, WindowOptions};
use std::collections::HashSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};
use terrell::Error;
use terrell::drivers::view::{self, Input, Key, Pass, Request, Viewer};

/// The viewer's key for a window key pressed with Shift held or not, if it has one.
fn key(k: K, shift: bool) -> Option<Key> {
    Some(match k {
        K::T if shift => Key::TechniqueBack,
        K::W => Key::W,
        K::A => Key::A,
        K::S => Key::S,
        K::D => Key::D,
        K::Q => Key::Q,
        K::E => Key::E,
        K::Equal | K::NumPadPlus => Key::Plus,
        K::Minus | K::NumPadMinus => Key::Minus,
        K::Space => Key::Space,
        K::Key1 => Key::Aberration,
        K::Key2 => Key::Headlight,
        K::Key3 => Key::Doppler,
        K::Key4 => Key::LightTravel,
        K::B => Key::Back,
        K::V => Key::Ahead,
        K::Comma => Key::Slower,
        K::Period => Key::Faster,
        K::J => Key::Journey,
        K::T => Key::Technique,
        K::Tab => Key::Split,
        K::LeftBracket => Key::ScrubBack,
        K::RightBracket => Key::ScrubForward,
        K::P => Key::Still,
        K::O => Key::SceneFile,
        K::H | K::F1 => Key::Help,
        K::Escape => Key::Escape,
        _ => return None,
    })
}

/// Every key that went down, in order, from the window's event stream: a tap shorter than a
/// frame (a press and its release between two frames) is not lost, and a held key's repeats
/// are not presses.
#[derive(Default)]
struct Presses {
    /// Each press, with whether Shift was held.
    pressed: Vec<(K, bool)>,
    down: HashSet<K>,
}

struct Listener(Arc<Mutex<Presses>>);

impl InputCallback for Listener {
    fn add_char(&mut self, _: u32) {}
    fn set_key_state(&mut self, key: K, down: bool) {
        let Ok(mut p) = self.0.lock() else { return };
        if down {
            if p.down.insert(key) {
                let shift = p.down.contains(&K::LeftShift) || p.down.contains(&K::RightShift);
                p.pressed.push((key, shift));
            }
        } else {
            p.down.remove(&key);
        }
    }
}

/// Opens a window titled `title` and runs `viewer` in it until Esc or the window closes;
/// `request` does what the viewer asks (write a still or a scene file) and returns the line
/// to print.
pub fn run(
    viewer: &mut Viewer,
    title: &str,
    latency_log: Option<&std::path::Path>,
    request: &mut dyn FnMut(Request, &Viewer) -> Result<String, Error>,
) -> Result<(), Error> {
    // With a latency log: each key press's frame, as "KEY SHOWN_US READ_US" (microseconds
    // since the Unix epoch when the frame that first reflects it was on screen, and when the
    // viewer read the press), for a driver that knows when it sent the key
    // (benches/view-latency).
    let mut log = match latency_log {
        Some(path) => {
            Some(std::fs::File::create(path).map_err(|e| Error::file(path, e.to_string()))?)
        }
        None => None,
    };
    let unix_us = || {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_micros())
    };
    let (w, h) = viewer.window();
    let mut window =
        Window::new(title, w as usize, h as usize, WindowOptions::default()).map_err(|e| {
            Error::Option {
                option: "view",
                message: format!("cannot open a window ({e}): terrell view needs a display (X11)"),
            }
        })?;
    // No frame-rate cap: a frame is shown as soon as it is rendered.
    window.set_target_fps(0);
    let presses = Arc::new(Mutex::new(Presses::default()));
    window.set_input_callback(Box::new(Listener(Arc::clone(&presses))));
    let mut pixels = vec![0u32; w as usize * h as usize];
    let mut mouse: Option<(f32, f32)> = None;
    // Passes render on a worker thread, so that input is read every couple of milliseconds
    // while a frame renders, and a refinement pass is stopped as soon as the view changes.
    let world = viewer.world();
    std::thread::scope(|scope| {
        let (jobs, job_queue) = mpsc::channel::<(Pass, Arc<AtomicBool>)>();
        let (results, done) = mpsc::channel();
        scope.spawn(move || {
            for (pass, stop) in job_queue {
                if results.send(view::run(world, pass, &stop)).is_err() {
                    break;
                }
            }
        });
        // The job in flight: its stop flag, whether it is a moving frame, and the presses it
        // is the first to show.
        let mut in_flight: Option<(Arc<AtomicBool>, bool)> = None;
        let (mut unplanned, mut planned) = (Vec::new(), Vec::new());
        let mut last = Instant::now();
        while window.is_open() {
            let now = Instant::now();
            let dt = (now - last).as_secs_f64().min(0.25);
            last = now;
            let mut changed = false;
            let pressed = presses
                .lock()
                .map(|mut p| std::mem::take(&mut p.pressed))
                .unwrap_or_default();
            for (k, shift) in pressed {
                let Some(k) = key(k, shift) else { continue };
                unplanned.push((k, unix_us()));
                changed = true;
                match viewer.input(Input::Press(k)) {
                    Some(Request::Quit) => {
                        // (A refinement pass in flight ends at once; the scope waits for it.)
                        if let Some((stop, _)) = &in_flight {
                            stop.store(true, Ordering::Relaxed);
                        }
                        return Ok(());
                    }
                    Some(r) => eprintln!("{}", request(r, viewer)?),
                    None => {}
                }
            }
            for k in window.get_keys().into_iter().filter_map(|k| key(k, false)) {
                viewer.input(Input::Hold(k, dt));
                changed |= matches!(view::controls::action(k), view::Action::Steer(..));
            }
            let pos = window.get_mouse_pos(MouseMode::Pass);
            match (window.get_mouse_down(MouseButton::Left), pos, mouse) {
                (true, Some(p), Some(m)) => {
                    viewer.input(Input::Drag((p.0 - m.0) as f64, (p.1 - m.1) as f64));
                    changed |= p != m;
                    mouse = Some(p);
                }
                (true, p, _) => mouse = p,
                (false, ..) => mouse = None,
            }
            if let Some((_, dy)) = window.get_scroll_wheel()
                && dy != 0.0
            {
                viewer.input(Input::Wheel(dy.signum() as f64));
                changed = true;
            }
            viewer.advance(dt);
            // The user changed the view: a refinement pass of the old one is of no use.
            if let (true, Some((stop, false))) = (changed, &in_flight) {
                stop.store(true, Ordering::Relaxed);
            }
            let mut picture_ready = false;
            if let Ok(rendered) = done.try_recv() {
                in_flight = None;
                // (A pass finished after the user switched to panels is not shown.)
                if !viewer.panels() {
                    picture_ready = viewer.show(rendered?).is_some();
                }
            }
            if viewer.panels() && in_flight.is_none() {
                // Techniques and journey views render in place (their panels are not passes).
                picture_ready = viewer.frame()?.is_some();
                planned.append(&mut unplanned);
            }
            if picture_ready {
                if let Some(picture) = viewer.picture() {
                    for (p, rgb) in pixels.iter_mut().zip(picture.pixels()) {
                        let [r, g, b] = rgb.0;
                        *p = (r as u32) << 16 | (g as u32) << 8 | b as u32;
                    }
                }
                window
                    .update_with_buffer(&pixels, w as usize, h as usize)
                    .map_err(|e| Error::Option {
                        option: "view",
                        message: format!("cannot show the frame: {e}"),
                    })?;
                if let Some(log) = &mut log {
                    use std::io::Write;
                    let now = unix_us();
                    for (k, read) in planned.drain(..) {
                        let _ = writeln!(log, "{k:?} {now} {read}");
                    }
                }
            } else {
                window.update();
            }
            let mut idle = false;
            if in_flight.is_none() && !viewer.panels() {
                match viewer.plan()? {
                    Some(pass) => {
                        let stop = Arc::new(AtomicBool::new(false));
                        in_flight = Some((Arc::clone(&stop), pass.moving()));
                        planned.append(&mut unplanned);
                        if jobs.send((pass, stop)).is_err() {
                            return Err(Error::Option {
                                option: "view",
                                message: "the render thread stopped".into(),
                            });
                        }
                    }
                    // Converged and unchanged: only listen, using next to no CPU.
                    None => {
                        idle = true;
                        unplanned.clear();
                        planned.clear();
                    }
                }
            }
            if viewer.panels() && !picture_ready {
                idle = true;
            }
            std::thread::sleep(Duration::from_millis(if idle { 16 } else { 2 }));
        }
        Ok(())
    })
}
