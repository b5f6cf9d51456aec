//! Whether the system's file dialog can be used.
//!
//! The app's system file dialogs go through rfd's `xdg-portal` backend, that is through the
//! FileChooser interface of xdg-desktop-portal on the D-Bus session bus. On a desktop
//! without the portal (or a portal without a FileChooser backend: a bare X11 window
//! manager, Xvfb, a container), rfd answers at once as if the user had cancelled, so every
//! Open, Save and Export would silently do nothing. [`file_chooser_usable`] asks the bus
//! first: `org.freedesktop.DBus.Properties.Get("org.freedesktop.portal.FileChooser",
//! "version")` on `org.freedesktop.portal.Desktop` at `/org/freedesktop/portal/desktop`,
//! with a method timeout of [`TIMEOUT`]. Any error (no session bus, no portal, no
//! FileChooser, no answer in time) means "not usable", and the app then uses its built-in
//! dialog ([`crate::filedialog`]).
//!
//! The check runs once, on a thread started with the app ([`Probe::spawn`]); the first
//! file dialog waits for its answer if it has not come yet, at most [`WAIT`].
//!
//! The environment variable [`ENV`] (`CURVEFOLD_FILE_DIALOG`) forces the choice:
//! `builtin` always uses the built-in dialog, `system` always the system's (without the
//! check); unset or empty, the check decides. Another value is reported on stderr and
//! ignored.

use std::sync::mpsc;
use std::time::Duration;

/// The environment variable that forces the file dialog: `builtin` or `system`.
pub const ENV: &str = "CURVEFOLD_FILE_DIALOG";

/// The D-Bus method timeout of the check.
pub const TIMEOUT: Duration = Duration::from_secs(2);

/// How long a file dialog waits for a check that has not answered yet (the connection to
/// the bus, then the call with its [`TIMEOUT`]); no answer by then counts as "not usable".
pub const WAIT: Duration = Duration::from_millis(2500);

/// The file dialog that [`ENV`] asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Forced {
    /// `builtin`: the app's own dialog.
    Builtin,
    /// `system`: the system's (portal) dialog, without checking for it.
    System,
}

/// Reads a value of [`ENV`]: `Ok(None)` for none (unset or empty), an error message for a
/// value that is neither `builtin` nor `system` (case-insensitive, surrounding spaces
/// ignored).
pub fn parse_forced(value: Option<&str>) -> Result<Option<Forced>, String> {
    let v = value.map(str::trim).unwrap_or("");
    if v.is_empty() {
        Ok(None)
    } else if v.eq_ignore_ascii_case("builtin") {
        Ok(Some(Forced::Builtin))
    } else if v.eq_ignore_ascii_case("system") {
        Ok(Some(Forced::System))
    } else {
        Err(format!(
            "{ENV}={v:?} is neither builtin nor system; ignored"
        ))
    }
}

/// [`parse_forced`] on the environment; a bad value is reported on stderr and ignored.
pub fn forced_from_env() -> Option<Forced> {
    let v = std::env::var(ENV).ok();
    parse_forced(v.as_deref()).unwrap_or_else(|e| {
        eprintln!("curvefold-gui: {e}");
        None
    })
}

/// Whether the FileChooser portal answers on the session bus (blocks up to about
/// [`TIMEOUT`]; run it off the UI thread, see [`Probe`]).
pub fn file_chooser_usable() -> bool {
    futures_lite::future::block_on(async {
        file_chooser_version(zbus::connection::Builder::session()?).await
    })
    .is_ok()
}

/// [`file_chooser_usable`] on the bus at the D-Bus `address` (as in
/// `DBUS_SESSION_BUS_ADDRESS`, e.g. `unix:path=/run/user/1000/bus`).
pub fn file_chooser_usable_at(address: &str) -> bool {
    futures_lite::future::block_on(async {
        file_chooser_version(zbus::connection::Builder::address(address)?).await
    })
    .is_ok()
}

/// The FileChooser portal's `version` property, through the connection `builder` makes.
async fn file_chooser_version(builder: zbus::connection::Builder<'_>) -> zbus::Result<u32> {
    let conn = builder.method_timeout(TIMEOUT).build().await?;
    let reply = conn
        .call_method(
            Some("org.freedesktop.portal.Desktop"),
            "/org/freedesktop/portal/desktop",
            Some("org.freedesktop.DBus.Properties"),
            "Get",
            &("org.freedesktop.portal.FileChooser", "version"),
        )
        .await?;
    let v: zbus::zvariant::OwnedValue = reply.body().deserialize()?;
    Ok(u32::try_from(v)?)
}

/// The answer of [`file_chooser_usable`], computed on a thread of its own.
#[derive(Debug)]
pub struct Probe {
    rx: Option<mpsc::Receiver<bool>>,
    answer: Option<bool>,
}

impl Probe {
    /// Starts the check on a thread.
    pub fn spawn() -> Self {
        let (tx, rx) = mpsc::channel();
        let started = std::thread::Builder::new()
            .name("portal-check".into())
            .spawn(move || {
                // The receiver may be gone (the app quit or stopped waiting).
                let _ = tx.send(file_chooser_usable());
            });
        match started {
            Ok(_) => Self {
                rx: Some(rx),
                answer: None,
            },
            Err(_) => Self::answered(false),
        }
    }

    /// A probe that already has its answer (for tests).
    pub fn answered(usable: bool) -> Self {
        Self {
            rx: None,
            answer: Some(usable),
        }
    }

    /// The answer if it has come, without waiting.
    pub fn try_answer(&mut self) -> Option<bool> {
        if self.answer.is_none()
            && let Some(rx) = &self.rx
        {
            match rx.try_recv() {
                Ok(a) => self.answer = Some(a),
                Err(mpsc::TryRecvError::Disconnected) => self.answer = Some(false),
                Err(mpsc::TryRecvError::Empty) => {}
            }
        }
        self.answer
    }

    /// The answer, waiting for it at most [`WAIT`] (then: not usable).
    pub fn usable(&mut self) -> bool {
        if let Some(a) = self.try_answer() {
            return a;
        }
        let a = (self.rx.as_ref()).is_some_and(|rx| rx.recv_timeout(WAIT).unwrap_or(false));
        self.answer = Some(a);
        self.rx = None;
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_environment_variable_forces_a_dialog() {
        assert_eq!(parse_forced(None), Ok(None));
        assert_eq!(parse_forced(Some("")), Ok(None));
        assert_eq!(parse_forced(Some(" builtin ")), Ok(Some(Forced::Builtin)));
        assert_eq!(parse_forced(Some("BUILTIN")), Ok(Some(Forced::Builtin)));
        assert_eq!(parse_forced(Some("system")), Ok(Some(Forced::System)));
        let e = parse_forced(Some("gtk")).expect_err("not a choice");
        assert!(e.contains(ENV) && e.contains("gtk"), "{e}");
    }

    /// No bus at the address: not usable, and quickly (no wait for a timeout).
    #[test]
    fn no_bus_means_no_portal() {
        let t = std::time::Instant::now();
        assert!(!file_chooser_usable_at(
            "unix:path=/nonexistent/curvefold-test/bus"
        ));
        assert!(!file_chooser_usable_at("not an address"));
        assert!(t.elapsed() < TIMEOUT, "{:?}", t.elapsed());
    }

    #[test]
    fn a_probe_keeps_its_answer() {
        let mut p = Probe::answered(false);
        assert_eq!(p.try_answer(), Some(false));
        assert!(!p.usable());
        let mut p = Probe::answered(true);
        assert!(p.usable());
        // A real check answers within its bound, whatever this machine has.
        let mut p = Probe::spawn();
        let t = std::time::Instant::now();
        let _ = p.usable();
        assert!(t.elapsed() <= WAIT + Duration::from_millis(500));
        assert!(p.try_answer().is_some());
    }
}
