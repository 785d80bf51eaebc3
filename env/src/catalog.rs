//! The object catalog: every object type Hearth knows, with its affordances
//! (iTHOR property lists as used by TEACh), nominal size, render shape,
//! appearance and slicing products.
//!
//! This is data, not code branches: [`ObjectType::ALL`] walks every type and
//! [`ObjectType::info`] returns its [`TypeInfo`]. Type names use TEACh's
//! spelling (`CounterTop`, `StoveBurner`) so results read like the papers.

use serde::{Deserialize, Serialize};

/// Affordance and property bits of an object type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Affordances(pub u32);

impl Affordances {
    /// Can be picked up and carried.
    pub const PICKUPABLE: Affordances = Affordances(1 << 0);
    /// Other objects can be placed on or in it.
    pub const RECEPTACLE: Affordances = Affordances(1 << 1);
    /// Opens and closes.
    pub const OPENABLE: Affordances = Affordances(1 << 2);
    /// Switches on and off.
    pub const TOGGLEABLE: Affordances = Affordances(1 << 3);
    /// Can be sliced with a knife.
    pub const SLICEABLE: Affordances = Affordances(1 << 4);
    /// Can be cooked by a heat source.
    pub const COOKABLE: Affordances = Affordances(1 << 5);
    /// Can be dirty (and cleaned under a running faucet).
    pub const DIRTYABLE: Affordances = Affordances(1 << 6);
    /// Can hold a liquid.
    pub const FILLABLE: Affordances = Affordances(1 << 7);
    /// Can break.
    pub const BREAKABLE: Affordances = Affordances(1 << 8);
    /// Can be used up.
    pub const USED_UP: Affordances = Affordances(1 << 9);
    /// A non-empty set of no bits.
    pub const NONE: Affordances = Affordances(0);

    /// Whether every bit of `o` is set.
    pub const fn has(self, o: Affordances) -> bool {
        self.0 & o.0 == o.0
    }
    /// Union of two sets.
    pub const fn or(self, o: Affordances) -> Affordances {
        Affordances(self.0 | o.0)
    }
}

impl std::ops::BitOr for Affordances {
    type Output = Affordances;
    fn bitor(self, o: Affordances) -> Affordances {
        self.or(o)
    }
}

/// The primitive a type is drawn and collided as. Sizes come from the object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Shape {
    /// A solid box.
    Box,
    /// An upright cylinder.
    Cylinder,
    /// A sphere (squashed to the size box).
    Sphere,
    /// A thin flat box lying down (books, laptops, cutting boards).
    Slab,
    /// A thin vertical panel against a wall (paintings, mirrors, windows, TV screens).
    Panel,
    /// A table: top slab on four legs.
    Table,
    /// A closed box with a hinged front door (cabinets, fridges, microwaves, safes).
    Cabinet,
    /// A box with a front that slides out (drawers).
    Drawer,
    /// An open-topped box (basins, bathtubs, garbage cans, boxes, hampers).
    Basin,
    /// A seat: base, cushion and back (sofas, arm chairs, chairs).
    Seat,
}

/// Where a receptacle holds things.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Surface {
    /// Not a receptacle.
    None,
    /// On its top face.
    Top,
    /// Inside a closable interior (reachable only when open, if openable).
    Inside,
    /// Inside an open-topped basin.
    Basin,
}

/// Procedural texture of a type's surfaces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Texture {
    /// A flat colour.
    Plain,
    /// Wood grain stripes.
    Wood,
    /// A checker pattern.
    Checker,
    /// Horizontal stripes.
    Stripes,
    /// Speckled noise.
    Noise,
    /// Square tiles with grout lines.
    Tile,
    /// Woven fabric.
    Fabric,
    /// Brushed metal.
    Metal,
}

/// Which rooms a type appears in (bit per [`RoomType`](crate::world::RoomType)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rooms(pub u8);

impl Rooms {
    /// Kitchens.
    pub const K: Rooms = Rooms(1);
    /// Living rooms.
    pub const L: Rooms = Rooms(2);
    /// Bedrooms.
    pub const B: Rooms = Rooms(4);
    /// Bathrooms.
    pub const T: Rooms = Rooms(8);
    /// Every room.
    pub const ALL: Rooms = Rooms(15);
    /// No room (products of state changes only).
    pub const NONE: Rooms = Rooms(0);
}

/// Everything the simulator knows about one object type.
#[derive(Clone, Copy, Debug)]
pub struct TypeInfo {
    /// TEACh's name of the type.
    pub name: &'static str,
    /// Affordances and properties.
    pub affordances: Affordances,
    /// Nominal size (width x, height y, depth z) in metres; scenes may scale furniture.
    pub size: [f32; 3],
    /// Render and collision primitive.
    pub shape: Shape,
    /// Where it holds other objects.
    pub surface: Surface,
    /// Base colour (sRGB).
    pub color: [u8; 3],
    /// Procedural texture.
    pub texture: Texture,
    /// Rooms it spawns in.
    pub rooms: Rooms,
    /// What slicing produces: the product type and how many pieces.
    pub slices_into: Option<(ObjectType, u8)>,
    /// Whether it is furniture fixed to the floorplan (never placed per episode).
    pub fixed: bool,
}

macro_rules! catalog {
    ($( $ty:ident : $aff:expr, [$w:expr, $h:expr, $d:expr], $shape:ident, $surf:ident,
        [$r:expr, $g:expr, $b:expr], $tex:ident, $rooms:expr, $slice:expr, $fixed:expr; )*) => {
        /// An object type (TEACh spelling). The discriminant is a stable id.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        #[repr(u16)]
        pub enum ObjectType { $( #[allow(missing_docs)] $ty, )* }

        impl ObjectType {
            /// Every type, in id order.
            pub const ALL: &'static [ObjectType] = &[ $( ObjectType::$ty, )* ];

            /// The catalog entry of this type.
            pub fn info(self) -> &'static TypeInfo {
                &TABLE[self as usize]
            }
        }

        static TABLE: &[TypeInfo] = &[ $( TypeInfo {
            name: stringify!($ty),
            affordances: $aff,
            size: [$w, $h, $d],
            shape: Shape::$shape,
            surface: Surface::$surf,
            color: [$r, $g, $b],
            texture: Texture::$tex,
            rooms: $rooms,
            slices_into: $slice,
            fixed: $fixed,
        }, )* ];
    };
}

const P: Affordances = Affordances::PICKUPABLE;
const R: Affordances = Affordances::RECEPTACLE;
const O: Affordances = Affordances::OPENABLE;
const T: Affordances = Affordances::TOGGLEABLE;
const S: Affordances = Affordances::SLICEABLE;
const C: Affordances = Affordances::COOKABLE;
const D: Affordances = Affordances::DIRTYABLE;
const F: Affordances = Affordances::FILLABLE;
const B: Affordances = Affordances::BREAKABLE;
const U: Affordances = Affordances::USED_UP;
const N: Affordances = Affordances::NONE;

const fn a(x: &[Affordances]) -> Affordances {
    let mut acc = 0;
    let mut i = 0;
    while i < x.len() {
        acc |= x[i].0;
        i += 1;
    }
    Affordances(acc)
}

const KL: Rooms = Rooms(1 | 2);
const KLB: Rooms = Rooms(1 | 2 | 4);
const LB: Rooms = Rooms(2 | 4);
const LBT: Rooms = Rooms(2 | 4 | 8);
const BT: Rooms = Rooms(4 | 8);

catalog! {
    // ---- small objects (pickupable) ----
    AlarmClock:   P, [0.14, 0.10, 0.07], Box, None, [200, 60, 50], Plain, LB, None, false;
    AluminumFoil: P, [0.30, 0.06, 0.06], Cylinder, None, [200, 200, 210], Metal, Rooms::K, None, false;
    Apple:        a(&[P, S]), [0.08, 0.08, 0.08], Sphere, None, [200, 30, 35], Noise, Rooms::K, Some((ObjectType::AppleSliced, 4)), false;
    AppleSliced:  P, [0.07, 0.03, 0.05], Box, None, [240, 230, 180], Noise, Rooms::NONE, None, false;
    BaseballBat:  P, [0.07, 0.07, 0.85], Cylinder, None, [170, 120, 70], Wood, Rooms::B, None, false;
    BasketBall:   P, [0.24, 0.24, 0.24], Sphere, None, [220, 110, 30], Stripes, Rooms::B, None, false;
    Book:         a(&[P, O]), [0.16, 0.04, 0.23], Slab, None, [60, 80, 160], Stripes, KLB, None, false;
    Boots:        P, [0.12, 0.25, 0.28], Box, None, [90, 60, 40], Fabric, Rooms::B, None, false;
    Bottle:       a(&[P, F, B]), [0.07, 0.25, 0.07], Cylinder, None, [60, 150, 90], Plain, Rooms::K, None, false;
    Bowl:         a(&[P, R, D, F, B]), [0.16, 0.07, 0.16], Cylinder, Top, [230, 225, 210], Plain, KL, None, false;
    Box:          a(&[P, R, O]), [0.35, 0.22, 0.30], Basin, Basin, [180, 140, 90], Noise, LB, None, false;
    Bread:        a(&[P, S]), [0.12, 0.12, 0.28], Box, None, [200, 150, 80], Noise, Rooms::K, Some((ObjectType::BreadSliced, 6)), false;
    BreadSliced:  a(&[P, C]), [0.11, 0.11, 0.03], Box, None, [235, 200, 140], Noise, Rooms::NONE, None, false;
    ButterKnife:  P, [0.02, 0.02, 0.20], Box, None, [190, 190, 200], Metal, Rooms::K, None, false;
    Candle:       a(&[P, T]), [0.06, 0.14, 0.06], Cylinder, None, [240, 235, 220], Plain, LBT, None, false;
    CD:           P, [0.12, 0.01, 0.12], Cylinder, None, [210, 210, 230], Metal, Rooms::B, None, false;
    CellPhone:    a(&[P, T, B]), [0.07, 0.01, 0.14], Slab, None, [30, 30, 35], Plain, KLB, None, false;
    Cloth:        a(&[P, D]), [0.25, 0.02, 0.25], Slab, None, [120, 160, 200], Fabric, BT, None, false;
    CreditCard:   P, [0.085, 0.005, 0.055], Slab, None, [60, 140, 200], Plain, KLB, None, false;
    Cup:          a(&[P, R, D, F, B]), [0.08, 0.10, 0.08], Cylinder, Top, [220, 230, 240], Plain, Rooms::K, None, false;
    DishSponge:   P, [0.10, 0.04, 0.07], Box, None, [230, 210, 60], Noise, Rooms::K, None, false;
    Dumbbell:     P, [0.30, 0.10, 0.10], Cylinder, None, [50, 50, 60], Metal, Rooms::B, None, false;
    Egg:          a(&[P, S, B]), [0.05, 0.06, 0.05], Sphere, None, [245, 235, 215], Plain, Rooms::K, Some((ObjectType::EggCracked, 1)), false;
    EggCracked:   a(&[P, C]), [0.09, 0.02, 0.09], Cylinder, None, [250, 220, 90], Plain, Rooms::NONE, None, false;
    Fork:         P, [0.03, 0.02, 0.19], Box, None, [200, 200, 205], Metal, Rooms::K, None, false;
    HandTowel:    P, [0.25, 0.35, 0.04], Panel, None, [230, 230, 240], Fabric, Rooms::T, None, false;
    Kettle:       a(&[P, O, F]), [0.20, 0.22, 0.16], Cylinder, None, [150, 150, 160], Metal, Rooms::K, None, false;
    KeyChain:     P, [0.06, 0.02, 0.04], Box, None, [210, 180, 60], Metal, KLB, None, false;
    Knife:        P, [0.03, 0.02, 0.30], Box, None, [175, 180, 190], Metal, Rooms::K, None, false;
    Ladle:        P, [0.08, 0.05, 0.32], Box, None, [190, 190, 195], Metal, Rooms::K, None, false;
    Laptop:       a(&[P, O, T, B]), [0.34, 0.03, 0.24], Slab, None, [70, 70, 80], Metal, LB, None, false;
    Lettuce:      a(&[P, S]), [0.16, 0.15, 0.16], Sphere, None, [90, 170, 60], Noise, Rooms::K, Some((ObjectType::LettuceSliced, 7)), false;
    LettuceSliced: P, [0.14, 0.03, 0.05], Box, None, [140, 200, 90], Noise, Rooms::NONE, None, false;
    Mug:          a(&[P, R, D, F, B]), [0.09, 0.10, 0.09], Cylinder, Top, [170, 70, 60], Plain, Rooms::K, None, false;
    Newspaper:    P, [0.30, 0.02, 0.40], Slab, None, [215, 215, 205], Stripes, Rooms::L, None, false;
    Pan:          a(&[P, R, D]), [0.27, 0.06, 0.27], Cylinder, Top, [60, 60, 65], Metal, Rooms::K, None, false;
    PaperTowelRoll: a(&[P, U]), [0.12, 0.26, 0.12], Cylinder, None, [245, 245, 240], Fabric, Rooms::K, None, false;
    Pen:          P, [0.015, 0.015, 0.14], Box, None, [30, 60, 180], Plain, KLB, None, false;
    Pencil:       P, [0.012, 0.012, 0.17], Box, None, [240, 190, 40], Plain, KLB, None, false;
    PepperShaker: P, [0.04, 0.09, 0.04], Cylinder, None, [40, 40, 40], Plain, Rooms::K, None, false;
    Pillow:       P, [0.50, 0.14, 0.35], Box, None, [200, 180, 220], Fabric, LB, None, false;
    Plate:        a(&[P, R, D, B]), [0.25, 0.02, 0.25], Cylinder, Top, [245, 245, 245], Plain, KL, None, false;
    Plunger:      P, [0.12, 0.45, 0.12], Cylinder, None, [120, 70, 40], Plain, Rooms::T, None, false;
    Pot:          a(&[P, R, D, F]), [0.24, 0.16, 0.24], Cylinder, Top, [120, 120, 130], Metal, Rooms::K, None, false;
    Potato:       a(&[P, S, C]), [0.09, 0.07, 0.12], Sphere, None, [160, 120, 70], Noise, Rooms::K, Some((ObjectType::PotatoSliced, 5)), false;
    PotatoSliced: a(&[P, C]), [0.08, 0.02, 0.06], Box, None, [230, 210, 150], Noise, Rooms::NONE, None, false;
    RemoteControl: P, [0.05, 0.03, 0.18], Box, None, [40, 40, 45], Plain, Rooms::L, None, false;
    SaltShaker:   P, [0.04, 0.09, 0.04], Cylinder, None, [235, 235, 235], Plain, Rooms::K, None, false;
    ScrubBrush:   P, [0.10, 0.30, 0.10], Cylinder, None, [60, 130, 200], Plain, Rooms::T, None, false;
    SoapBar:      P, [0.09, 0.03, 0.06], Box, None, [240, 180, 200], Plain, Rooms::T, None, false;
    SoapBottle:   a(&[P, U]), [0.07, 0.18, 0.07], Cylinder, None, [90, 200, 180], Plain, Rooms(1 | 8), None, false;
    Spatula:      P, [0.07, 0.03, 0.30], Box, None, [40, 40, 40], Plain, Rooms::K, None, false;
    Spoon:        P, [0.04, 0.02, 0.17], Box, None, [200, 200, 205], Metal, Rooms::K, None, false;
    SprayBottle:  P, [0.08, 0.24, 0.08], Cylinder, None, [70, 120, 220], Plain, Rooms::T, None, false;
    Statue:       a(&[P, B]), [0.12, 0.25, 0.12], Cylinder, None, [190, 175, 140], Noise, KLB, None, false;
    TableTopDecor: P, [0.15, 0.18, 0.15], Sphere, None, [150, 100, 170], Checker, Rooms::L, None, false;
    TeddyBear:    P, [0.25, 0.30, 0.20], Sphere, None, [170, 120, 80], Fabric, Rooms::B, None, false;
    TennisRacket: P, [0.28, 0.03, 0.66], Slab, None, [60, 160, 80], Checker, Rooms::B, None, false;
    TissueBox:    a(&[P, U]), [0.24, 0.10, 0.12], Box, None, [120, 180, 230], Stripes, LBT, None, false;
    ToiletPaper:  a(&[P, U]), [0.11, 0.10, 0.11], Cylinder, None, [250, 250, 250], Fabric, Rooms::T, None, false;
    Tomato:       a(&[P, S]), [0.08, 0.07, 0.08], Sphere, None, [220, 40, 30], Plain, Rooms::K, Some((ObjectType::TomatoSliced, 7)), false;
    TomatoSliced: P, [0.07, 0.015, 0.07], Cylinder, None, [230, 80, 60], Noise, Rooms::NONE, None, false;
    Towel:        P, [0.40, 0.55, 0.05], Panel, None, [240, 240, 250], Fabric, Rooms::T, None, false;
    Vase:         a(&[P, B]), [0.12, 0.28, 0.12], Cylinder, None, [60, 120, 170], Checker, KLB, None, false;
    Watch:        P, [0.05, 0.02, 0.05], Cylinder, None, [180, 150, 60], Metal, LB, None, false;
    WateringCan:  a(&[P, F]), [0.25, 0.22, 0.12], Box, None, [60, 170, 90], Plain, Rooms::L, None, false;
    WineBottle:   a(&[P, F, B]), [0.08, 0.32, 0.08], Cylinder, None, [60, 20, 40], Plain, Rooms::K, None, false;
    // ---- furniture and fixtures (fixed to the floorplan) ----
    ArmChair:     R, [0.90, 0.85, 0.90], Seat, Top, [110, 80, 60], Fabric, Rooms::L, None, true;
    Bathtub:      R, [1.60, 0.55, 0.80], Basin, Basin, [240, 240, 240], Plain, Rooms::T, None, true;
    BathtubBasin: R, [1.44, 0.40, 0.64], Basin, Basin, [225, 230, 235], Plain, Rooms::T, None, true;
    Bed:          a(&[R, D]), [1.60, 0.55, 2.00], Box, Top, [230, 225, 215], Fabric, Rooms::B, None, true;
    Blinds:       O, [1.00, 1.20, 0.04], Panel, None, [225, 220, 200], Stripes, LB, None, true;
    Cabinet:      a(&[R, O]), [0.50, 0.70, 0.55], Cabinet, Inside, [190, 160, 120], Wood, Rooms(1 | 8), None, true;
    Chair:        R, [0.45, 0.90, 0.45], Seat, Top, [150, 110, 70], Wood, KLB, None, true;
    CoffeeMachine: a(&[R, T]), [0.25, 0.38, 0.28], Box, Top, [40, 40, 45], Metal, Rooms::K, None, true;
    CoffeeTable:  R, [1.10, 0.45, 0.60], Table, Top, [120, 85, 55], Wood, Rooms::L, None, true;
    CounterTop:   R, [1.00, 0.90, 0.60], Box, Top, [205, 200, 190], Noise, Rooms::K, None, true;
    Desk:         R, [1.30, 0.75, 0.65], Table, Top, [160, 120, 80], Wood, Rooms::B, None, true;
    DeskLamp:     T, [0.18, 0.45, 0.18], Cylinder, None, [230, 210, 120], Plain, Rooms::B, None, true;
    DiningTable:  R, [1.40, 0.76, 0.90], Table, Top, [140, 95, 60], Wood, KL, None, true;
    Drawer:       a(&[R, O]), [0.50, 0.18, 0.50], Drawer, Inside, [180, 150, 110], Wood, Rooms(1 | 4 | 8), None, true;
    Dresser:      R, [1.20, 0.85, 0.50], Box, Top, [150, 105, 70], Wood, Rooms::B, None, true;
    Faucet:       T, [0.08, 0.25, 0.15], Cylinder, None, [200, 200, 210], Metal, Rooms(1 | 8), None, true;
    Floor:        N, [1.00, 0.01, 1.00], Slab, None, [170, 140, 100], Wood, Rooms::ALL, None, true;
    FloorLamp:    T, [0.35, 1.60, 0.35], Cylinder, None, [220, 200, 160], Plain, Rooms::L, None, true;
    Fridge:       a(&[R, O]), [0.80, 1.80, 0.75], Cabinet, Inside, [225, 228, 232], Metal, Rooms::K, None, true;
    GarbageCan:   R, [0.35, 0.50, 0.35], Basin, Basin, [90, 90, 95], Metal, Rooms::ALL, None, true;
    HandTowelHolder: R, [0.30, 0.05, 0.08], Box, Top, [180, 180, 185], Metal, Rooms::T, None, true;
    HousePlant:   F, [0.35, 0.70, 0.35], Cylinder, None, [50, 130, 60], Noise, KLB, None, true;
    LaundryHamper: R, [0.45, 0.60, 0.40], Basin, Basin, [200, 190, 160], Fabric, BT, None, true;
    LightSwitch:  T, [0.08, 0.12, 0.02], Panel, None, [240, 240, 235], Plain, Rooms::ALL, None, true;
    Microwave:    a(&[R, O, T]), [0.50, 0.30, 0.38], Cabinet, Inside, [50, 50, 55], Metal, Rooms::K, None, true;
    Mirror:       a(&[D, B]), [0.60, 0.80, 0.02], Panel, None, [190, 215, 230], Metal, BT, None, true;
    Ottoman:      R, [0.60, 0.42, 0.60], Box, Top, [120, 70, 70], Fabric, Rooms::L, None, true;
    Painting:     N, [0.80, 0.60, 0.03], Panel, None, [180, 120, 90], Checker, LB, None, true;
    Safe:         a(&[R, O]), [0.45, 0.45, 0.45], Cabinet, Inside, [70, 75, 80], Metal, Rooms::B, None, true;
    Shelf:        R, [0.90, 0.04, 0.35], Slab, Top, [170, 130, 90], Wood, LBT, None, true;
    ShowerCurtain: O, [1.50, 1.80, 0.02], Panel, None, [150, 200, 220], Stripes, Rooms::T, None, true;
    ShowerDoor:   a(&[O, B]), [0.90, 1.90, 0.03], Panel, None, [200, 225, 235], Plain, Rooms::T, None, true;
    ShowerGlass:  B, [0.90, 1.90, 0.03], Panel, None, [205, 228, 238], Plain, Rooms::T, None, true;
    ShowerHead:   T, [0.12, 0.08, 0.12], Cylinder, None, [200, 200, 210], Metal, Rooms::T, None, true;
    SideTable:    R, [0.50, 0.60, 0.45], Table, Top, [150, 110, 75], Wood, LB, None, true;
    Sink:         R, [0.70, 0.90, 0.60], Box, Top, [210, 205, 195], Noise, Rooms(1 | 8), None, true;
    SinkBasin:    R, [0.50, 0.15, 0.40], Basin, Basin, [215, 220, 225], Metal, Rooms(1 | 8), None, true;
    Sofa:         R, [2.00, 0.85, 0.90], Seat, Top, [80, 100, 140], Fabric, Rooms::L, None, true;
    Stool:        R, [0.40, 0.65, 0.40], Table, Top, [130, 90, 60], Wood, Rooms::K, None, true;
    StoveBurner:  a(&[R, T]), [0.22, 0.02, 0.22], Cylinder, Top, [35, 35, 35], Metal, Rooms::K, None, true;
    StoveKnob:    T, [0.05, 0.05, 0.03], Cylinder, None, [220, 220, 220], Metal, Rooms::K, None, true;
    Television:   a(&[T, B]), [1.00, 0.60, 0.08], Panel, None, [20, 20, 25], Plain, LB, None, true;
    Toaster:      a(&[R, T]), [0.28, 0.20, 0.18], Box, Top, [200, 200, 205], Metal, Rooms::K, None, true;
    Toilet:       a(&[R, O]), [0.40, 0.75, 0.65], Basin, Basin, [245, 245, 245], Plain, Rooms::T, None, true;
    ToiletPaperHanger: R, [0.15, 0.05, 0.10], Box, Top, [190, 190, 195], Metal, Rooms::T, None, true;
    TowelHolder:  R, [0.60, 0.05, 0.08], Box, Top, [190, 190, 195], Metal, Rooms::T, None, true;
    TVStand:      R, [1.30, 0.50, 0.45], Box, Top, [90, 70, 55], Wood, Rooms::L, None, true;
    Wall:         N, [1.00, 2.60, 0.10], Box, None, [225, 220, 210], Plain, Rooms::ALL, None, true;
    Window:       B, [1.00, 1.20, 0.04], Panel, None, [180, 210, 240], Plain, LBT, None, true;
}

impl ObjectType {
    /// TEACh's name of the type.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// Looks a type up by TEACh's name (exact, case-sensitive).
    pub fn from_name(name: &str) -> Option<ObjectType> {
        ObjectType::ALL.iter().copied().find(|t| t.name() == name)
    }

    /// Whether the type has every bit of `a`.
    pub fn has(self, a: Affordances) -> bool {
        self.info().affordances.has(a)
    }

    /// The stable integer id (the enum discriminant), used as a semantic class id.
    pub fn id(self) -> u16 {
        self as u16
    }

    /// Looks a type up by its stable id.
    pub fn from_id(id: u16) -> Option<ObjectType> {
        ObjectType::ALL.get(id as usize).copied()
    }

    /// The class used by task definitions: SinkBasin counts as Sink and
    /// BathtubBasin as Bathtub (docs/teach-rules.md section 8).
    pub fn task_class(self) -> ObjectType {
        match self {
            ObjectType::SinkBasin => ObjectType::Sink,
            ObjectType::BathtubBasin => ObjectType::Bathtub,
            t => t,
        }
    }

    /// Whether this is the basin of a sink or a bathtub (what a faucet fills).
    pub fn is_basin(self) -> bool {
        matches!(self, ObjectType::SinkBasin | ObjectType::BathtubBasin)
    }

    /// Whether liquid poured onto it drains away: a sink or a bathtub, or
    /// either's basin (TEACh accepts all four as Pour targets).
    pub fn drains(self) -> bool {
        matches!(self.task_class(), ObjectType::Sink | ObjectType::Bathtub)
    }

    /// The whole type a slice product is cut from (Tomato for TomatoSliced,
    /// Egg for EggCracked); `None` for everything that is not a slice product.
    pub fn slice_source(self) -> Option<ObjectType> {
        static SOURCES: std::sync::OnceLock<Vec<Option<ObjectType>>> = std::sync::OnceLock::new();
        let table = SOURCES.get_or_init(|| {
            let mut v = vec![None; ObjectType::ALL.len()];
            for s in ObjectType::ALL {
                if let Some((p, _)) = s.info().slices_into {
                    v[p.id() as usize] = Some(*s);
                }
            }
            v
        });
        table[self.id() as usize]
    }

    /// Whether the type is a knife that can slice.
    pub fn is_knife(self) -> bool {
        matches!(self, ObjectType::Knife | ObjectType::ButterKnife)
    }
}

/// Type sets used by task definitions (docs/teach-rules.md section 8).
pub mod classes {
    use super::ObjectType::{self, *};
    /// Tables.
    pub const TABLES: &[ObjectType] = &[CoffeeTable, Desk, DiningTable, Shelf, SideTable];
    /// Drinkware.
    pub const DRINKWARE: &[ObjectType] = &[Bottle, Cup, Mug];
    /// Dishware.
    pub const DISHWARE: &[ObjectType] = &[Bowl, Plate];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_least_eighty_types_with_unique_names() {
        assert!(ObjectType::ALL.len() >= 80, "{}", ObjectType::ALL.len());
        for (i, t) in ObjectType::ALL.iter().enumerate() {
            assert_eq!(t.id() as usize, i);
            assert_eq!(ObjectType::from_name(t.name()), Some(*t));
            assert_eq!(ObjectType::from_id(t.id()), Some(*t));
        }
    }

    #[test]
    fn affordance_lists_match_teach() {
        let names = |a: Affordances| -> Vec<&str> {
            ObjectType::ALL
                .iter()
                .filter(|t| t.has(a))
                .map(|t| t.name())
                .collect()
        };
        assert_eq!(
            names(Affordances::SLICEABLE),
            ["Apple", "Bread", "Egg", "Lettuce", "Potato", "Tomato"]
        );
        assert_eq!(
            names(Affordances::COOKABLE),
            ["BreadSliced", "EggCracked", "Potato", "PotatoSliced"]
        );
        assert_eq!(
            names(Affordances::DIRTYABLE),
            ["Bowl", "Cloth", "Cup", "Mug", "Pan", "Plate", "Pot", "Bed", "Mirror"]
        );
        assert_eq!(
            names(Affordances::FILLABLE),
            [
                "Bottle",
                "Bowl",
                "Cup",
                "Kettle",
                "Mug",
                "Pot",
                "WateringCan",
                "WineBottle",
                "HousePlant"
            ]
        );
        assert_eq!(names(Affordances::PICKUPABLE).len(), 67);
        assert_eq!(
            names(Affordances::USED_UP),
            ["PaperTowelRoll", "SoapBottle", "TissueBox", "ToiletPaper"]
        );
        assert_eq!(names(Affordances::OPENABLE).len(), 13);
        assert_eq!(names(Affordances::TOGGLEABLE).len(), 14);
        assert_eq!(names(Affordances::RECEPTACLE).len(), 39);
    }

    #[test]
    fn sliceables_name_a_product() {
        for t in ObjectType::ALL {
            assert_eq!(
                t.has(Affordances::SLICEABLE),
                t.info().slices_into.is_some(),
                "{}",
                t.name()
            );
            if let Some((p, n)) = t.info().slices_into {
                assert!(n >= 1 && p.has(Affordances::PICKUPABLE));
            }
        }
    }

    #[test]
    fn receptacles_have_a_surface() {
        for t in ObjectType::ALL {
            assert_eq!(
                t.has(Affordances::RECEPTACLE),
                t.info().surface != Surface::None,
                "{}",
                t.name()
            );
            assert!(t.info().size.iter().all(|s| *s > 0.0));
        }
    }
}
