//! The sweep's heat map: cells where the grid puts them, coloured by value on the viridis
//! scale (its published end colours), infeasible cells hatched, failed points grey, the
//! feasibility boundary drawn, and grids that do not fit refused.

use m16ib_viz::{heat_map_png, HeatMap};

struct Image {
    w: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn px(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.w + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

fn decode(png: &[u8]) -> Image {
    let mut reader = png::Decoder::new(std::io::Cursor::new(png)).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1000, 640));
    buf.truncate(info.buffer_size());
    Image { w: info.width as usize, rgb: buf }
}

fn near(a: [u8; 3], b: [u8; 3], tol: u8) -> bool {
    a.iter().zip(b).all(|(&x, y)| x.abs_diff(y) <= tol)
}

#[test]
fn cells_show_value_feasibility_and_failures() {
    // 2 × 2: (x0, y0) low and feasible, (x1, y0) high and infeasible, (x0, y1) failed, (x1, y1) mid.
    let values = [0.0, 10.0, f64::NAN, 5.0];
    let feasible = [true, false, false, true];
    let png = heat_map_png(&HeatMap {
        title: "t",
        subtitle: "s",
        x: ("mass (kg)", &[1.0, 2.0]),
        y: ("time (s)", &[1.0, 2.0]),
        value_label: "v",
        values: &values,
        feasible: &feasible,
    })
    .unwrap();
    let img = decode(&png);
    // The data area: x 112 … 740, y 80 … 544; cells 314 × 232 px, y up.
    let centre = |ix: usize, iy: usize| (112 + 314 * ix + 157, 544 - 232 * iy - 116);
    let cell = |ix: usize, iy: usize| {
        let (cx, cy) = centre(ix, iy);
        (cx - 60..cx + 60).flat_map(move |x| (cy - 60..cy + 60).map(move |y| (x, y)))
    };
    // viridis(0) = #440154 and viridis(1) = #fde725 (matplotlib's ends).
    let bad: Vec<_> = cell(0, 0)
        .filter(|&(x, y)| !near(img.px(x, y), [68, 1, 84], 2))
        .take(3)
        .map(|(x, y)| (x, y, img.px(x, y)))
        .collect();
    assert!(bad.is_empty(), "{bad:?}");
    let high: Vec<[u8; 3]> = cell(1, 0).map(|(x, y)| img.px(x, y)).collect();
    assert!(high.iter().any(|&p| near(p, [253, 231, 37], 2)), "the high cell keeps its colour between hatches");
    assert!(high.iter().any(|&p| near(p, [255, 255, 255], 40)), "the infeasible cell is hatched");
    assert!(cell(0, 1).any(|(x, y)| near(img.px(x, y), [200, 200, 200], 2)), "a failed point is grey");
    assert!(cell(1, 1).all(|(x, y)| !near(img.px(x, y), [255, 255, 255], 40)), "a feasible cell is not hatched");
    // The boundary between (0, 0) and (1, 0), and between (1, 0) and (1, 1), is red.
    let (bx, by) = (112 + 314, 544 - 116);
    assert!(near(img.px(bx, by), [200, 30, 30], 40), "{:?}", img.px(bx, by));
    let (bx, by) = (112 + 314 + 157, 544 - 232);
    assert!(near(img.px(bx, by), [200, 30, 30], 40), "{:?}", img.px(bx, by));
}

#[test]
fn a_grid_that_does_not_fit_is_refused() {
    let map = HeatMap {
        title: "t",
        subtitle: "s",
        x: ("x", &[1.0, 2.0]),
        y: ("y", &[1.0]),
        value_label: "v",
        values: &[1.0],
        feasible: &[true, true],
    };
    let e = heat_map_png(&map).unwrap_err().to_string();
    assert!(e.contains("heat map") && e.contains("2 × 1"), "{e}");
}
